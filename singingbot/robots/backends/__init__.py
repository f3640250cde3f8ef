"""The built-in ``--robot`` backends: one file each, providing ``PLUGIN`` (a ``RobotBackend``).

The file's name is the backend's ``--robot`` name and its docstring's first line is the ``--robot`` help.
"""
