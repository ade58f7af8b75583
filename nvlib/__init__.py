"""nvlib: the computational companion of a course on nonlinear vibrations.

``import nvlib as nv`` gives a flat namespace of systems, models and analyses; the
plotting and widget helpers live in ``nv.plotting`` and ``nv.widgets``.  Importing nvlib
changes no global state (no matplotlib style, backend or numpy print options) and does
not import matplotlib, sympy or ipywidgets until a function needs them.
"""
from .systems import Model, Param, System, numerical_jacobian
from .models import (COMMON_EQUATIONS, DoublePendulum, Duffing, DuffingMathieu, Hill,
                     LinearSDOF, Mathieu, MultiFrequencyDuffing, Pendulum,
                     QuadraticCubicOscillator, Rayleigh, StronglyForcedDuffing, TunedAbsorber,
                     VanDerPol, WeaklyForcedDuffing, Lorenz, SpringPendulum,
                     HopfLienard, WeakFreeOscillator, DecayLawOscillator, ForcedVanDerPol)
from .results import Result, ResponseCurve, ResultList
from .simulate import Oscillation, Trajectory, measure_oscillation, sampled_maxima, simulate
from .ensemble import EnsembleResult, integrate_ensemble
from .linear import (ModalAnalysis, ModalResponse, damping_ratio, damping_regime,
                     forced_response, free_response, harmonic_response,
                     magnification_factor, modal_analysis, modal_response,
                     natural_frequency, peak_magnification, phase_angle, rayleigh_coefficients,
                     rayleigh_damping, resonance_frequency, steady_state, transmissibility)
from .beams import END_CONDITIONS, BeamModes, beam_modes, beam_roots, characteristic_equation
from .conservative import (ConservativeSDOF, Equilibrium, duffing_free_frequency,
                           duffing_free_period, pendulum_period)
from .equilibria import (FIXED_POINT_GALLERY, FixedPoint, classify_eigenvalues,
                         find_fixed_point, find_fixed_points, linear_flow)
from .linearity import SuperpositionTest, check_superposition
from .basins import Basin, basin_of_attraction
from .harmonic_balance import (ForcedMDOF, FrequencyResponse, HarmonicBalanceResponse,
                               HarmonicBalanceSolution, IncrementalHarmonicBalance,
                               duffing_frequency_response, harmonic_balance_branch,
                               harmonic_balance_residual, harmonic_balance_response,
                               incremental_harmonic_balance, solve_harmonic_balance)
from .sweeps import Sweep, frequency_sweep, map_parameters
from .maps import (DiscreteMap, HenonMap, HyperplaneMap, LogisticMap, MapModel, MapOrbit,
                   StroboscopicMap, poincare_section)
from .chaos import (LargestLyapunov, LyapunovSpectrum, OrbitDiagram, largest_lyapunov_exponent,
                    lyapunov_spectrum, orbit_diagram)
from .routes import (FEIGENBAUM_DELTA, ArnoldTongues, AttractorMerging, ChaosSurvey, DevilsStaircase,
                     IntermittencyScaling, PeriodDoublingCascade, RotationNumbers, SineCircleMap,
                     arnold_tongues, attractor_merging, chaos_survey, devils_staircase,
                     feigenbaum_delta, feigenbaum_ratios, intermittency_scaling,
                     period_doubling_cascade, rotation_numbers)
from .spectra import HarmonicContent, Spectrum, amplitude_spectrum, steady_state_spectrum
from .floquet import (FloquetResult, VariationalSolution, classify_multipliers, monodromy,
                      simulate_variational)
from .shooting import PeriodicOrbit, shoot
from .continuation import (Branch, SpecialPoint, branch_values_at, continuation,
                           continue_equilibria, continue_periodic_orbits, continue_limit_cycles,
                           switch_branch)
from .attractors import (AttractorClassification, ForcedBasin, basin_of_forced,
                         classify_attractors)
from .cellmap import CellMapping, simple_cell_mapping
from .galerkin import (GalerkinModes, ReducedModel, galerkin_modes, reduce_inextensible_cantilever,
                       reduce_stretched_beam, reduce_string)
from .stability import (TRACE_DETERMINANT_REGIONS, Definiteness, LyapunovTest, RouthHurwitz,
                        TraceDeterminantPath, characteristic_polynomial,
                        classify_trace_determinant, lyapunov_derivative, lyapunov_test,
                        routh_hurwitz, trace_determinant_path)
from .manifolds import SaddleManifolds, saddle_manifolds
from .bifurcation import (NORMAL_FORMS, BifurcationDiagram, ClosedFormBranch, CuspPoint,
                          DuffingSlowFlow, EigenvalueCrossing, EigenvaluePath, FoldCurve, Hopf,
                          ImperfectPitchfork, Pitchfork, SaddleNode, Transcritical,
                          bifurcation_normal_form, continue_folds, eigenvalue_path)
from .primary_resonance import (BasinSeparation, ForceResponse, ResonanceDashboard, curve_separates_basins,
                        duffing_cusp, duffing_force_response, duffing_mms_slow_flow,
                        force_response_folds, mms_parameters, resonance_dashboard)
from .beams import (AttachedMassModes, attached_mass_equation, attached_mass_modes,
                    attached_mass_roots, frequency_ratio_map, tuned_mass_positions)
from .galerkin import attached_mass_galerkin_modes
from .models import StandardMathieu
from .models import ParametricTwoDOF
from .floquet import ensemble_monodromy
from .parametric import (HillConvergence, StabilityChart, damped_threshold, hill_convergence,
                         hill_trace, hill_trace_convergence, ince_strutt_chart, mathieu_characteristic,
                         mathieu_parametric_amplitude, min_hill_harmonics, SandwichBeam,
                         InstabilityChart, parametric_instability_chart, bolotin_boundaries,
                         combination_boundaries)
from .models import CubicTwoDOF
from .nnm import (Backbone, NNMFirstOrder, internal_resonance_energy, nnm_backbone,
                  nnm_branch_switch, nnm_first_order)
from .models import HardForcedOscillator
from .hard_excitation import (HARD_RESONANCES, Entrainment, HardResonance, ResonanceResponse,
                         ResonanceState, HarmonicMap, compare_regions, entrainment,
                         hard_resonance, harmonic_map)
from .melnikov import (HomoclinicTangency, ManifoldSplitting, Melnikov, homoclinic_tangency,
                       manifold_splitting, melnikov, two_well_homoclinic_orbit,
                       two_well_melnikov_threshold)
from .fractals import (BoxCounting, UncertaintyExponent, boundary_cells, box_counting_dimension,
                       uncertainty_exponent)
from .conservative import duffing_free_response
from .free_oscillations import (BACKBONE_METHODS, BackboneComparison, FreeHarmonicBalance,
                                FreeOscillationHarmonics, WellEscape, compare_backbones,
                                free_harmonic_balance, free_oscillation_harmonics, well_escape)
from .identification import (DAMPING_LAWS, DampingIdentification, DecayFit, decay_peaks,
                             identify_damping)
from .self_excited import AIRY_ALPHA, froude_amplitude, relaxation_period
from .models import FroudePendulum
from . import numerics


def __getattr__(name):
    """Load the sympy-based modules on first use, so that ``import nvlib`` stays light."""
    import importlib
    if name in ("mechanics", "perturbation", "workbench"):
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'nvlib' has no attribute {name!r}")
from . import figures, plotting, widgets

__version__ = "0.1.0"
