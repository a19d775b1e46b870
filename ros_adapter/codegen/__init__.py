"""The code generators the set-up runs (``scripts/setup.sh``), without catkin.

:mod:`.msggen` turns the interface definitions in ``msg/`` into importable Python
(``python -m ros_adapter.codegen.msggen``); :mod:`.cfggen` turns
``config/Attention.cfg`` into the dynamic_reconfigure Config module
(``python -m ros_adapter.codegen.cfggen``); :mod:`.cli` is the command line both share
(``[--out DIR] [--if-changed]``). Nothing here imports rospy or the rest of
``ros_adapter``: it runs before the generated types exist.
"""
