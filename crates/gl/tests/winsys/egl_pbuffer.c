/* egl_pbuffer.c: EGL on the default display (X11 when DISPLAY is set, else surfaceless) and,
 * with the argument "surfaceless", on the surfaceless platform: a pbuffer, an OpenGL context,
 * the probe scene. A second argument "glvnd" says that libglvnd's libEGL and libGL stand in
 * between: eglBindAPI is then libEGL's own (it accepts OpenGL ES without asking the vendor),
 * and glVertex3f is libGL's dispatch function, not illum's. */
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include "probe.h"

int main(int argc, char **argv)
{
    int surfaceless = argc > 1 && strcmp(argv[1], "surfaceless") == 0;
    int glvnd = argc > 2 && strcmp(argv[2], "glvnd") == 0;
    const char *name = surfaceless ? "egl_surfaceless" : "egl_pbuffer";
    EGLDisplay dpy;
    if (surfaceless) {
        const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        CHECK(client && strstr(client, "EGL_MESA_platform_surfaceless"), "client extensions: %s", client);
        dpy = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    } else {
        dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    }
    CHECK(dpy != EGL_NO_DISPLAY, "a display");
    EGLint major = 0, minor = 0;
    CHECK(eglInitialize(dpy, &major, &minor) && major == 1 && minor == 5, "EGL 1.5, got %d.%d", major, minor);
    CHECK(strcmp(eglQueryString(dpy, EGL_CLIENT_APIS), "OpenGL") == 0, "client APIs");
    CHECK(glvnd || (!eglBindAPI(EGL_OPENGL_ES_API) && eglGetError() == EGL_BAD_PARAMETER), "no OpenGL ES");
    CHECK(eglBindAPI(EGL_OPENGL_API), "eglBindAPI(EGL_OPENGL_API)");
    const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_RED_SIZE,
                              8, EGL_DEPTH_SIZE, 24, EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    CHECK(eglChooseConfig(dpy, attribs, &config, 1, &n) && n == 1, "eglChooseConfig");
    const EGLint pb_attribs[] = {EGL_WIDTH, 48, EGL_HEIGHT, 36, EGL_NONE};
    EGLSurface pb = eglCreatePbufferSurface(dpy, config, pb_attribs);
    CHECK(pb != EGL_NO_SURFACE, "eglCreatePbufferSurface: 0x%x", eglGetError());
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 1, EGL_CONTEXT_MINOR_VERSION, 5, EGL_NONE};
    EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx_attribs);
    CHECK(ctx != EGL_NO_CONTEXT, "eglCreateContext: 0x%x", eglGetError());
    CHECK(eglMakeCurrent(dpy, pb, pb, ctx), "eglMakeCurrent: 0x%x", eglGetError());
    CHECK(eglGetCurrentContext() == ctx && eglGetCurrentSurface(EGL_DRAW) == pb, "current");
    CHECK(strncmp((const char *)glGetString(GL_VERSION), "1.5", 3) == 0, "GL_VERSION %s", glGetString(GL_VERSION));
    draw_scene();
    check_scene(name, 48, 36);
    EGLint w = 0;
    CHECK(eglQuerySurface(dpy, pb, EGL_WIDTH, &w) && w == 48, "EGL_WIDTH %d", w);
    CHECK(eglSwapBuffers(dpy, pb), "a pbuffer swap does nothing");
    check_scene("after eglSwapBuffers", 48, 36);
    void (*vertex)(GLfloat, GLfloat, GLfloat) = (void (*)(GLfloat, GLfloat, GLfloat))eglGetProcAddress("glVertex3f");
    CHECK(vertex != NULL && (glvnd || vertex == glVertex3f), "eglGetProcAddress(glVertex3f)");
    CHECK(eglGetProcAddress("eglNoSuchFunction") == NULL, "unknown names are NULL");
    CHECK(eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT), "released");
    CHECK(eglDestroyContext(dpy, ctx) && eglDestroySurface(dpy, pb), "destroyed");
    CHECK(eglTerminate(dpy), "eglTerminate");
    return finish(name);
}
