# Table of contents (Jupyter Book 1, sphinx-external-toc). Only files listed here are built.
# Lecture notebooks live in ../lectures and are reached through the book/lectures symlink.
# When a lecture notebook is added, list it under its module here and update the module's
# overview page (tests/test_notebook_structure.py checks that every lecture is listed).
format: jb-book
root: intro
parts:
  - caption: "Module 1 — Introduction"
    chapters:
      - file: modules/m1-introduction
      - file: lectures/m1-introduction/l01-linear-nonlinear-systems
      - file: lectures/m1-introduction/l02-linear-systems-review
      - file: lectures/m1-introduction/l03-qualitative-analysis
  - caption: "Module 2 — Deriving nonlinear equations of motion"
    chapters:
      - file: modules/m2-equations-of-motion
      - file: lectures/m2-equations-of-motion/l04-force-moment-sdof
      - file: lectures/m2-equations-of-motion/l05-force-moment-mdof
      - file: lectures/m2-equations-of-motion/l06-dalembert-continuous
      - file: lectures/m2-equations-of-motion/l07-extended-hamilton
      - file: lectures/m2-equations-of-motion/l08-lagrange
      - file: lectures/m2-equations-of-motion/l09-galerkin
      - file: lectures/m2-equations-of-motion/l10-ordering-scaling
  - caption: "Module 3 — Approximate (perturbation) methods"
    chapters:
      - file: modules/m3-perturbation-methods
      - file: lectures/m3-perturbation-methods/l11-straightforward-expansions
      - file: lectures/m3-perturbation-methods/l12-lindstedt-poincare
      - file: lectures/m3-perturbation-methods/l13-modified-lindstedt-poincare
      - file: lectures/m3-perturbation-methods/l14-multiple-scales-free
      - file: lectures/m3-perturbation-methods/l15-multiple-scales-forced
      - file: lectures/m3-perturbation-methods/l16-harmonic-balance
      - file: lectures/m3-perturbation-methods/l17-averaging
      - file: lectures/m3-perturbation-methods/l18-generalized-averaging
      - file: lectures/m3-perturbation-methods/l19-normal-forms
      - file: lectures/m3-perturbation-methods/l20-incremental-harmonic-balance
      - file: lectures/m3-perturbation-methods/l21-intrinsic-multiple-scale-harmonic-balance
      - file: lectures/m3-perturbation-methods/l22-higher-order-multiple-scales
  - caption: "Module 4 — Stability and bifurcation"
    chapters:
      - file: modules/m4-stability-bifurcation
      - file: lectures/m4-stability-bifurcation/l23-stability-of-fixed-points
      - file: lectures/m4-stability-bifurcation/l24-bifurcation-of-fixed-points
      - file: lectures/m4-stability-bifurcation/l25-stability-of-periodic-response
      - file: lectures/m4-stability-bifurcation/l26-limit-cycles-and-bifurcation-of-periodic-response
      - file: lectures/m4-stability-bifurcation/l27-quasi-periodic-and-chaotic-response
  - caption: "Module 5 — Numerical techniques"
    chapters:
      - file: modules/m5-numerical-techniques
      - file: lectures/m5-numerical-techniques/l28-algebraic-differential-equations
      - file: lectures/m5-numerical-techniques/l29-model-reduction-continuation
      - file: lectures/m5-numerical-techniques/l30-poincare-basins-lyapunov
  - caption: "Module 6 — Applications"
    chapters:
      - file: modules/m6-applications
      - file: lectures/m6-applications/l31-conservative-cubic
      - file: lectures/m6-applications/l32-conservative-quadratic-cubic
      - file: lectures/m6-applications/l33-damping-laws
      - file: lectures/m6-applications/l34-negative-damping
      - file: lectures/m6-applications/l35-primary-resonance
      - file: lectures/m6-applications/l36-nonresonant-hard-excitation
      - file: lectures/m6-applications/l37-self-sustained-oscillation-under-forcing
      - file: lectures/m6-applications/l38-mdof-nonlinear-normal-modes
      - file: lectures/m6-applications/l39-parametric-excitation
      - file: lectures/m6-applications/l40-sandwich-beam-parametric-instability
      - file: lectures/m6-applications/l41-magnetoelastic-cantilever
      - file: lectures/m6-applications/l42-internal-resonance
  - caption: "Reference"
    chapters:
      - file: lectures/index
        title: Course map
      - file: lectures/notation
      - file: lectures/glossary
      - file: lectures/workbench
        title: Workbench — your own oscillator
      - file: reference
