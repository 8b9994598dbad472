"""Figures, videos and offscreen rendering.

Modules: ``plots`` (the paper's Figures 1-7 and S1-S2), ``plots_robustness``
(Figures S3 and S4), ``video`` (walks as MP4), ``rendering`` (the GL
backend, chosen before mujoco's first import).
"""
