"""Small constructor arguments of the Module 6 explorers, one file per lecture group.

Each ``<group>.py`` defines ``EXPLORERS`` ({short name: lambda widgets: explorer}) and
optionally ``FIGURE_ARGS`` ({short name: source text of the figure's arguments});
``tests/test_widgets.py`` merges them into its tables.
"""
