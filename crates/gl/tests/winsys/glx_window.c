/* glx_window.c: GLX 1.4 end to end: an FBConfig, a window, the probe scene swapped into it and
 * read back from the X server; a resized window; the front buffer after the swap; a pbuffer; a
 * second context sharing display lists; glXGetProcAddress. */
#include <GL/glx.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <dlfcn.h>
#include "probe.h"

static void check_server(Display *dpy, Window win, const char *what, int w, int h)
{
    XImage *img = XGetImage(dpy, win, 0, 0, w, h, AllPlanes, ZPixmap);
    CHECK(img != NULL, "%s: XGetImage", what);
    if (!img)
        return;
    unsigned long c = XGetPixel(img, w / 2, h / 2), k = XGetPixel(img, 1, h - 2);
    CHECK(c == 0xd6d6d6, "%s: the window's centre is 0x%06lx, expected 0xd6d6d6", what, c);
    CHECK(k == 0x000080, "%s: the window's corner is 0x%06lx, expected 0x000080", what, k);
    XDestroyImage(img);
}

int main(void)
{
    Display *dpy = XOpenDisplay(NULL);
    CHECK(dpy != NULL, "XOpenDisplay");
    if (!dpy)
        return finish("glx_window");
    int major = 0, minor = 0;
    CHECK(glXQueryVersion(dpy, &major, &minor) && major == 1 && minor == 4, "GLX 1.4, got %d.%d", major, minor);
    const int attribs[] = {GLX_DOUBLEBUFFER, True, GLX_RED_SIZE, 8, GLX_DEPTH_SIZE, 16, GLX_DRAWABLE_TYPE,
                           GLX_WINDOW_BIT | GLX_PBUFFER_BIT, None};
    int n = 0;
    GLXFBConfig *configs = glXChooseFBConfig(dpy, DefaultScreen(dpy), attribs, &n);
    CHECK(configs && n > 0, "glXChooseFBConfig");
    if (!configs)
        return finish("glx_window");
    GLXFBConfig config = configs[0];
    XFree(configs);
    int v = 0;
    CHECK(glXGetFBConfigAttrib(dpy, config, GLX_DOUBLEBUFFER, &v) == Success && v == 1, "double-buffered");
    XVisualInfo *vi = glXGetVisualFromFBConfig(dpy, config);
    CHECK(vi != NULL, "glXGetVisualFromFBConfig");
    Window root = RootWindow(dpy, vi->screen);
    XSetWindowAttributes swa = {0};
    swa.colormap = XCreateColormap(dpy, root, vi->visual, AllocNone);
    Window win = XCreateWindow(dpy, root, 0, 0, 64, 48, 0, vi->depth, InputOutput, vi->visual, CWColormap, &swa);
    XMapWindow(dpy, win);
    XSync(dpy, False);
    GLXContext ctx = glXCreateNewContext(dpy, config, GLX_RGBA_TYPE, NULL, True);
    CHECK(ctx != NULL && glXIsDirect(dpy, ctx), "glXCreateNewContext");
    CHECK(glXMakeContextCurrent(dpy, win, win, ctx), "glXMakeContextCurrent");
    CHECK(glXGetCurrentContext() == ctx && glXGetCurrentDrawable() == win && glXGetCurrentDisplay() == dpy,
          "current context, drawable and display");
    GLint vp[4];
    glGetIntegerv(GL_VIEWPORT, vp);
    CHECK(vp[2] == 64 && vp[3] == 48, "the viewport starts as the window: %dx%d", vp[2], vp[3]);
    draw_scene();
    check_scene("back buffer", 64, 48);
    glXSwapBuffers(dpy, win);
    check_server(dpy, win, "after the swap", 64, 48);
    glReadBuffer(GL_FRONT);
    check_scene("front buffer after the swap", 64, 48);
    glReadBuffer(GL_BACK);
    unsigned int qw = 0, qh = 0;
    glXQueryDrawable(dpy, win, GLX_WIDTH, &qw);
    glXQueryDrawable(dpy, win, GLX_HEIGHT, &qh);
    CHECK(qw == 64 && qh == 48, "glXQueryDrawable %ux%u", qw, qh);

    /* Resizing: the next frame is drawn at the window's new size. */
    XResizeWindow(dpy, win, 90, 30);
    XSync(dpy, False);
    glViewport(0, 0, 90, 30);
    draw_scene();
    check_scene("the resized back buffer", 90, 30);
    glXSwapBuffers(dpy, win);
    check_server(dpy, win, "after a resize", 90, 30);

    /* glXGetProcAddress answers every exported GL function and nothing else. */
    void *self = dlsym(RTLD_DEFAULT, "glVertex3f");
    CHECK(glXGetProcAddressARB((const GLubyte *)"glVertex3f") == (void (*)(void))self, "glVertex3f");
    CHECK(glXGetProcAddress((const GLubyte *)"glXSwapBuffers") != NULL, "glXSwapBuffers");
    CHECK(glXGetProcAddress((const GLubyte *)"glNoSuchFunctionEXT") == NULL, "an unknown name gives NULL");
    CHECK(glXGetProcAddress((const GLubyte *)"gluPerspective") == NULL, "GLU is not GL");

    /* A pbuffer, and a second context that shares the first one's display lists. */
    GLuint list = glGenLists(1);
    glNewList(list, GL_COMPILE);
    draw_scene();
    glEndList();
    const int pb_attribs[] = {GLX_PBUFFER_WIDTH, 32, GLX_PBUFFER_HEIGHT, 16, None};
    GLXPbuffer pb = glXCreatePbuffer(dpy, config, pb_attribs);
    CHECK(pb != 0, "glXCreatePbuffer");
    GLXContext ctx2 = glXCreateNewContext(dpy, config, GLX_RGBA_TYPE, ctx, True);
    CHECK(ctx2 != NULL, "a sharing context");
    CHECK(glXMakeContextCurrent(dpy, pb, pb, ctx2), "current on the pbuffer");
    CHECK(glIsList(list), "the shared list exists in the second context");
    glCallList(list);
    check_scene("pbuffer, shared list", 32, 16);
    glXQueryDrawable(dpy, pb, GLX_WIDTH, &qw);
    CHECK(qw == 32, "pbuffer width %u", qw);

    glXMakeCurrent(dpy, None, NULL);
    CHECK(glXGetCurrentContext() == NULL, "released");
    glXDestroyPbuffer(dpy, pb);
    glXDestroyContext(dpy, ctx2);
    glXDestroyContext(dpy, ctx);
    XDestroyWindow(dpy, win);
    XFree(vi);
    XCloseDisplay(dpy);
    return finish("glx_window");
}
