"""The operator panel (thesis 3.1, Figure 3.2) without ROS: the panel's model (selection,
validation, which controls are usable in which controller state, the alert log) in ``model``, the
Tk widgets in ``panel``. ``scripts/GUI.py`` connects them to the ROS topics."""
