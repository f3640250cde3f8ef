"""The few OpenGL 1.0 calls the flat sky fill makes, bound straight from the GL library PyOpenGL loaded.

``OpenGL.GL`` builds checked wrappers for every GL version at import (0.3-0.9 s of a command's start-up on a
2-core machine), and even PyOpenGL's raw functions import it on their first call for their error check. The
sky fill needs 22 fixed-function calls; :func:`gl_functions` binds them with ctypes from
``OpenGL.platform.PLATFORM.GL`` (the library MuJoCo's EGL or OSMesa context uses), as new function objects, so
PyOpenGL's own bindings are not touched. Errors are checked once per block of calls with ``glGetError``
(:func:`check_errors`). The constants are OpenGL's (``tests/test_sim_gl_direct.py`` compares them with
PyOpenGL's).
"""

from __future__ import annotations

import ctypes
import functools
from types import SimpleNamespace

from singingbot.errors import RenderBackendError

_E = ctypes.c_uint  # GLenum, GLbitfield, GLuint
_SIGNATURES: dict[str, tuple[type | None, tuple[type, ...]]] = {
    "glGenLists": (ctypes.c_uint, (ctypes.c_int,)),
    "glNewList": (None, (_E, _E)),
    "glEndList": (None, ()),
    "glCallList": (None, (_E,)),
    "glDeleteLists": (None, (_E, ctypes.c_int)),
    "glPushAttrib": (None, (_E,)),
    "glPopAttrib": (None, ()),
    "glEnable": (None, (_E,)),
    "glDisable": (None, (_E,)),
    "glDepthFunc": (None, (_E,)),
    "glDepthMask": (None, (ctypes.c_ubyte,)),
    "glDepthRange": (None, (ctypes.c_double, ctypes.c_double)),
    "glPolygonMode": (None, (_E, _E)),
    "glShadeModel": (None, (_E,)),
    "glMatrixMode": (None, (_E,)),
    "glPushMatrix": (None, ()),
    "glPopMatrix": (None, ()),
    "glLoadIdentity": (None, ()),
    "glColor3ub": (None, (ctypes.c_ubyte,) * 3),
    "glBegin": (None, (_E,)),
    "glEnd": (None, ()),
    "glVertex3f": (None, (ctypes.c_float,) * 3),
    "glGetError": (ctypes.c_uint, ()),
}

CONSTANTS = {
    "GL_NO_ERROR": 0x0,
    "GL_FALSE": 0x0,
    "GL_QUADS": 0x7,
    "GL_GEQUAL": 0x206,
    "GL_FRONT_AND_BACK": 0x408,
    "GL_CULL_FACE": 0xB44,
    "GL_LIGHTING": 0xB50,
    "GL_COLOR_MATERIAL": 0xB57,
    "GL_FOG": 0xB60,
    "GL_DEPTH_TEST": 0xB71,
    "GL_STENCIL_TEST": 0xB90,
    "GL_ALPHA_TEST": 0xBC0,
    "GL_BLEND": 0xBE2,
    "GL_SCISSOR_TEST": 0xC11,
    "GL_TEXTURE_2D": 0xDE1,
    "GL_COMPILE": 0x1300,
    "GL_MODELVIEW": 0x1700,
    "GL_PROJECTION": 0x1701,
    "GL_FILL": 0x1B02,
    "GL_FLAT": 0x1D00,
    "GL_TEXTURE_CUBE_MAP": 0x8513,
    "GL_ALL_ATTRIB_BITS": 0xFFFFFFFF,
}


@functools.cache
def gl_functions() -> SimpleNamespace:
    """The sky fill's GL functions and constants (attributes named as in OpenGL); call with a context current."""
    from OpenGL.platform import PLATFORM  # imported late: PyOpenGL binds its platform (EGL/OSMesa) at import

    functions = {
        name: ctypes.CFUNCTYPE(restype, *argtypes)((name, PLATFORM.GL))
        for name, (restype, argtypes) in _SIGNATURES.items()
    }
    return SimpleNamespace(**functions, **CONSTANTS)


def check_errors(what: str) -> None:
    """Raise :class:`~singingbot.errors.RenderBackendError` naming ``what`` if GL recorded an error since the
    last check."""
    gl = gl_functions()
    err = gl.glGetError()
    if err != gl.GL_NO_ERROR:
        raise RenderBackendError(f"{what}: OpenGL error 0x{err:04x}")
