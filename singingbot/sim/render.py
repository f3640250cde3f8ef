"""Off-screen rendering of Hobbs: EGL, falling back to OSMesa, with the neck pose applied as a rigid transform.

The face (skull + skin) is simulated in a head-fixed frame; the neck chain's ``head_mount`` body gives the
head's rotation R about the neck pivot p. Rendering the head rotated by R with a world-fixed camera and
lights is the same picture as rendering it unrotated with camera, lights and world-fixed geoms rotated by
R^T about p, which is what :meth:`OffscreenRenderer.render` does (no per-vertex work).

A skybox of one colour (the bundled scene's backdrop) is not drawn as MuJoCo's textured cylinder, which llvmpipe
shades and samples at every background pixel (~2 ms of a 256 px frame): after the scene, one flat quad at the
cleared depth paints the same bytes where nothing was drawn (docs/performance.md).
"""

import mujoco
import numpy as np

from singingbot.errors import RenderBackendError
from singingbot.gl_context import gl_context
from singingbot.sim.gl_direct import check_errors, gl_functions


class OffscreenRenderer:
    """Render square RGB frames from the model's ``front`` camera.

    Parameters
    ----------
    model : mujoco.MjModel
    size : int
        Frame width and height in pixels (even, at most the model's ``offwidth``).
    camera : str
        Name of a fixed camera in the model.
    fill_plain_sky : bool
        Paint a one-colour skybox as a flat fill instead of MuJoCo's textured cylinder (same pixels, less
        rasterising; no effect when the skybox has several colours). Settable between frames.
    """

    def __init__(self, model: mujoco.MjModel, size: int, camera: str = "front", *, fill_plain_sky: bool = True):
        if size > model.vis.global_.offwidth or size > model.vis.global_.offheight:
            raise RenderBackendError(
                f"render size {size} exceeds the model's offscreen buffer ({model.vis.global_.offwidth} px)"
            )
        self.model, self.size = model, size
        self._ctx = gl_context(size, size)
        self._scene = mujoco.MjvScene(model, maxgeom=2000)
        self._con = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if self._cam.fixedcamid < 0:
            raise RenderBackendError(f"camera {camera!r} not found in the model")
        self._opt = mujoco.MjvOption()
        self._rect = mujoco.MjrRect(0, 0, size, size)
        self._rgb = np.empty((size, size, 3), dtype=np.uint8)
        head_bodies = _subtree(model, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "head"))
        self._world_geoms = {g for g in range(model.ngeom) if model.geom_bodyid[g] not in head_bodies}
        self._mount = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "head_mount")
        self._sky_rgb = uniform_skybox_rgb(model)
        self._sky_list = _background_list(self._sky_rgb) if self._sky_rgb is not None else None
        self._fill_sky = False
        self.fill_plain_sky = fill_plain_sky

    def make_current(self) -> None:
        """Make this renderer's GL context the thread's current one again (after another renderer's was made)."""
        self._ctx.make_current()

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """Return the current frame, shape (size, size, 3) uint8 (a new array)."""
        self.update_scene(data)
        return self.draw()

    def update_scene(self, data: mujoco.MjData) -> None:
        """Copy the visual state out of ``data`` (fast); after this ``data`` may change before :meth:`draw`."""
        scn = self._scene
        mujoco.mjv_updateScene(self.model, data, self._opt, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL, scn)
        if self._mount >= 0:
            self._apply_head_pose(data.xmat[self._mount].reshape(3, 3), data.xpos[self._mount])
        self._fill_sky = self.fill_plain_sky and self._sky_list is not None and _sky_is_last(scn, self._opt)
        scn.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = not self._fill_sky

    def draw(self) -> np.ndarray:
        """Rasterise the scene captured by :meth:`update_scene`; returns (size, size, 3) uint8 (a new array)."""
        mujoco.mjr_render(self._rect, self._scene, self._con)
        if self._fill_sky:
            gl_functions().glCallList(self._sky_list)
        mujoco.mjr_readPixels(self._rgb, None, self._rect, self._con)
        return np.flipud(self._rgb).copy()

    def _apply_head_pose(self, rot: np.ndarray, pivot: np.ndarray) -> None:
        if np.allclose(rot, np.eye(3), atol=1e-9):
            return
        rt = rot.T
        scn = self._scene
        for cam in scn.camera:
            cam.pos[:] = pivot + rt @ (np.asarray(cam.pos) - pivot)
            cam.forward[:] = rt @ np.asarray(cam.forward)
            cam.up[:] = rt @ np.asarray(cam.up)
        for i in range(scn.nlight):
            light = scn.lights[i]
            light.pos[:] = pivot + rt @ (np.asarray(light.pos) - pivot)
            light.dir[:] = rt @ np.asarray(light.dir)
        for i in range(scn.ngeom):
            g = scn.geoms[i]
            if g.objtype == mujoco.mjtObj.mjOBJ_GEOM and g.objid in self._world_geoms:
                g.pos[:] = pivot + rt @ (np.asarray(g.pos) - pivot)
                g.mat[:] = rt @ np.asarray(g.mat).reshape(3, 3)

    def close(self) -> None:
        """Free the GL context."""
        if self._ctx is not None:
            if self._sky_list is not None:
                gl_functions().glDeleteLists(self._sky_list, 1)
            self._con.free()
            self._ctx.free()
            self._ctx = None


def uniform_skybox_rgb(model: mujoco.MjModel) -> tuple[int, int, int] | None:
    """The colour of the model's skybox if every texel has it, else None.

    None too when haze could be drawn over the skybox (MuJoCo draws it at the horizon of an infinite plane,
    size 0 x 0).

    Returns
    -------
    (r, g, b) in 0-255, or None
    """
    sky = [t for t in range(model.ntex) if model.tex_type[t] == mujoco.mjtTexture.mjTEXTURE_SKYBOX]
    if not sky:
        return None
    t = sky[0]  # MuJoCo draws the first skybox only
    n, ch = int(model.tex_width[t] * model.tex_height[t]), int(model.tex_nchannel[t])
    if ch < 3:
        return None
    texels = np.asarray(model.tex_data[model.tex_adr[t] : model.tex_adr[t] + n * ch]).reshape(n, ch)[:, :3]
    if not (texels == texels[0]).all():
        return None
    planes = model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE
    if (planes & (model.geom_size[:, 0] == 0) & (model.geom_size[:, 1] == 0)).any():
        return None
    return (int(texels[0, 0]), int(texels[0, 1]), int(texels[0, 2]))


def _sky_is_last(scn: mujoco.MjvScene, opt: mujoco.MjvOption) -> bool:
    """True if nothing MuJoCo draws after the skybox reaches the background, so a fill after the scene equals it.

    After the skybox ``mjr_render`` draws transparent geoms (alpha < 0.995, and planes seen from behind), labels
    and the frame; fog tints the skybox; the segmentation, id-colour and depth modes draw no skybox.
    """
    flags = scn.flags
    rnd = mujoco.mjtRndFlag
    if flags[rnd.mjRND_FOG] or flags[rnd.mjRND_SEGMENT] or flags[rnd.mjRND_IDCOLOR] or flags[rnd.mjRND_DEPTH]:
        return False
    if scn.framewidth or opt.label != mujoco.mjtLabel.mjLABEL_NONE:
        return False
    plane = mujoco.mjtGeom.mjGEOM_PLANE  # labels come only from opt.label, checked above
    for i in range(scn.ngeom):
        g = scn.geoms[i]
        if g.rgba[3] < 0.995 or g.type == plane:
            return False
    return True


def _background_list(rgb: tuple[int, int, int]) -> int:
    """A display list that paints ``rgb`` where the depth buffer still holds MuJoCo's clear value.

    MuJoCo clears depth to 0 and tests with GL_GEQUAL (reversed depth), so a full-screen quad forced to depth 0
    (``glDepthRange(0, 0)``) passes exactly where nothing was drawn; it writes no depth, and every state it
    touches is restored.
    """
    GL = gl_functions()
    for _ in range(16):  # errors left by earlier calls (not the list's) are not this list's to report
        if GL.glGetError() == GL.GL_NO_ERROR:
            break
    lst = GL.glGenLists(1)
    GL.glNewList(lst, GL.GL_COMPILE)
    GL.glPushAttrib(GL.GL_ALL_ATTRIB_BITS)
    for cap in (
        GL.GL_LIGHTING,
        GL.GL_TEXTURE_2D,
        GL.GL_TEXTURE_CUBE_MAP,
        GL.GL_FOG,
        GL.GL_BLEND,
        GL.GL_CULL_FACE,
        GL.GL_ALPHA_TEST,
        GL.GL_STENCIL_TEST,
        GL.GL_SCISSOR_TEST,
        GL.GL_COLOR_MATERIAL,
    ):
        GL.glDisable(cap)
    GL.glEnable(GL.GL_DEPTH_TEST)
    GL.glDepthFunc(GL.GL_GEQUAL)
    GL.glDepthMask(GL.GL_FALSE)
    GL.glDepthRange(0.0, 0.0)
    GL.glPolygonMode(GL.GL_FRONT_AND_BACK, GL.GL_FILL)
    GL.glShadeModel(GL.GL_FLAT)
    GL.glMatrixMode(GL.GL_PROJECTION)
    GL.glPushMatrix()
    GL.glLoadIdentity()
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glPushMatrix()
    GL.glLoadIdentity()
    GL.glColor3ub(*rgb)
    GL.glBegin(GL.GL_QUADS)
    for x, y in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        GL.glVertex3f(x, y, 0.0)
    GL.glEnd()
    GL.glPopMatrix()
    GL.glMatrixMode(GL.GL_PROJECTION)
    GL.glPopMatrix()
    GL.glMatrixMode(GL.GL_MODELVIEW)
    GL.glPopAttrib()
    GL.glEndList()
    check_errors("the flat sky fill's display list")
    return lst


def _subtree(model: mujoco.MjModel, root: int) -> set[int]:
    out = {root}
    for b in range(model.nbody):
        p = b
        while p > 0:
            if p == root:
                out.add(b)
                break
            p = model.body_parentid[p]
    return out
