"""``modkit view``: a design, a run folder's replay, or a run as it runs, in the browser, on
MuJoCo Studio's web viewer (MuJoCo 4.2's ``mujoco.studio``).

:mod:`~modkit.view.target` opens what is shown (and refuses a stranger's folder that does not
hold together), :mod:`~modkit.view.scene` marks the limbs, servos, load cells and the forward
arrow, :mod:`~modkit.view.replay` and :mod:`~modkit.view.player` replay a run,
:mod:`~modkit.view.panel` is the browser's modkit panel, :mod:`~modkit.view.server` serves it
(on this machine only unless asked), :mod:`~modkit.view.show` puts these together for
``modkit view`` and :mod:`~modkit.view.live` for ``modkit run --view``.
"""
