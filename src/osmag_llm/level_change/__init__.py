"""The ``ChangeLevel`` action's ROS-free parts: level connectors (:mod:`.connectors`) and the operator
implementation's request / confirmation logic (:mod:`.operator`); docs/navigation.md."""
