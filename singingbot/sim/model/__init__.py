"""The Hobbs MJCF generator, one job per module (``python scripts/build_hobbs.py`` runs it).

- :mod:`.motor_layout`: the motor layout the model is built for (a parameter; default: the robot YAML's),
- :mod:`.servos`: the physical servo classes and their MJCF ``<default>`` classes,
- :mod:`.linkages`: the linkage table (``singingbot/data/models/hobbs/linkages.yaml``) -> effector chains,
- :mod:`.parts`: what the model is made from (mesh, skin layout, motor layout, chains),
- :mod:`.meshes`: the geometry of the generated meshes (lid shells, teeth arches, the cranium),
- :mod:`.mesh_assets`: those meshes as ``assets/*.obj`` files,
- :mod:`.text`: the number format of the MJCF and OBJ text,
- :mod:`.mjcf`: the XML text of ``hobbs.xml``; :mod:`.scene`: that of ``scene.xml``,
- :mod:`.build`: writing the model folder.

Design: world frame = canonical face frame (x to the subject's left, y up, z out of the face; gravity -y).
A static ``head`` body holds the skull, eyes, teeth, mouth cavity, 29 servo horns and the effector bodies
that carry skin vertices; the skin is a 2D flex whose free vertices are bodies with three slide joints.
The neck is a separate 3-hinge chain ending in ``head_mount``, applied to the rendered head as a rigid
transform (:mod:`singingbot.sim.render`): skin vertex bodies inside a jointed subtree make MuJoCo warn
about a singular flex inertia. Every face motor is a position servo on a horn hinge (``<motor>_horn``);
equality joint couplings make effector joints follow the horn with a fixed ratio.
"""
