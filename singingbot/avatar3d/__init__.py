"""A 3D human avatar that sings: ARKit blendshapes on ICT-FaceKit's scanned face, rendered off-screen with OpenGL.

Data flow: :mod:`face_model` (npz or ICT-FaceKit folder, :mod:`obj_reader`) -> :mod:`names` (ARKit -> ICT)
-> :mod:`identity` + :mod:`blend` (vertices, normals, gaze) with :mod:`parts` (materials) -> :mod:`scene` (camera,
lights, material) -> :mod:`renderer` (vertex buffers updated in place) -> :mod:`video` (mp4 + song) and :mod:`side_by_side`.
"""

from singingbot.avatar3d.face_model import FaceModel, FaceModelError, load_face_model, locate_face_model
from singingbot.avatar3d.identity import MAX_IDENTITY, IdentityError
from singingbot.avatar3d.names import ICT_EXPRESSION_NAMES, UNSUPPORTED, arkit_to_ict_matrix
from singingbot.avatar3d.renderer import AvatarRenderer
from singingbot.avatar3d.video import AvatarResult, render_avatar_video

__all__ = [
    "AvatarRenderer",
    "AvatarResult",
    "FaceModel",
    "FaceModelError",
    "ICT_EXPRESSION_NAMES",
    "IdentityError",
    "MAX_IDENTITY",
    "UNSUPPORTED",
    "arkit_to_ict_matrix",
    "load_face_model",
    "locate_face_model",
    "render_avatar_video",
]
