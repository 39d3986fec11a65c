/* bad_use.c: GLX and EGL misuse gets the specification's errors, never a crash: MakeCurrent on
 * a destroyed context, a drawable of another display, a pbuffer over the maximum, wrong
 * attribute lists, a version that is not offered, a context current on another thread. */
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glx.h>
#include <GL/glxext.h>
#include <X11/Xlib.h>
#include <pthread.h>
#include "probe.h"

static int last_error, last_minor;

static int handler(Display *dpy, XErrorEvent *ev)
{
    (void)dpy;
    last_error = ev->error_code;
    last_minor = ev->minor_code;
    return 0;
}

static int error_base;
#define GLX_ERROR(e) (error_base + (e))
enum { GLXBadContext = 0, GLXBadDrawable = 2, GLXBadFBConfig = 9 };

#define EXPECT_X(call, code, what)                                                     \
    do {                                                                               \
        last_error = 0;                                                                \
        call;                                                                          \
        XSync(dpy, False);                                                             \
        CHECK(last_error == (code), "%s: X error %d, expected %d", what, last_error, code); \
    } while (0)

static Display *dpy;
static GLXFBConfig config;
static GLXContext busy;
static GLXPbuffer busy_pb;
static pthread_barrier_t barrier;

static void *hold(void *arg)
{
    (void)arg;
    glXMakeContextCurrent(dpy, busy_pb, busy_pb, busy);
    pthread_barrier_wait(&barrier); /* current here */
    pthread_barrier_wait(&barrier); /* the main thread has tried */
    glXMakeCurrent(dpy, None, NULL);
    return NULL;
}

int main(void)
{
    XInitThreads();
    dpy = XOpenDisplay(NULL);
    XSetErrorHandler(handler);
    int event_base;
    CHECK(glXQueryExtension(dpy, &error_base, &event_base), "glXQueryExtension");
    const int attribs[] = {GLX_DRAWABLE_TYPE, GLX_PBUFFER_BIT, None};
    int n = 0;
    GLXFBConfig *configs = glXChooseFBConfig(dpy, DefaultScreen(dpy), attribs, &n);
    config = configs[0];
    XFree(configs);
    const int pb_attribs[] = {GLX_PBUFFER_WIDTH, 8, GLX_PBUFFER_HEIGHT, 8, None};
    GLXPbuffer pb = glXCreatePbuffer(dpy, config, pb_attribs);

    /* MakeCurrent on a destroyed context. */
    GLXContext dead = glXCreateNewContext(dpy, config, GLX_RGBA_TYPE, NULL, True);
    glXDestroyContext(dpy, dead);
    EXPECT_X(CHECK(!glXMakeContextCurrent(dpy, pb, pb, dead), "a destroyed context is refused"),
             GLX_ERROR(GLXBadContext), "a destroyed context");
    EXPECT_X(glXDestroyContext(dpy, dead), GLX_ERROR(GLXBadContext), "destroying it again");

    /* A drawable of another display. */
    Display *other = XOpenDisplay(NULL);
    GLXFBConfig *oc = glXChooseFBConfig(other, DefaultScreen(other), attribs, &n);
    GLXPbuffer foreign = glXCreatePbuffer(other, oc[0], pb_attribs);
    XFree(oc);
    GLXContext ctx = glXCreateNewContext(dpy, config, GLX_RGBA_TYPE, NULL, True);
    EXPECT_X(CHECK(!glXMakeContextCurrent(dpy, foreign, foreign, ctx), "another display's pbuffer is refused"),
             GLX_ERROR(GLXBadDrawable), "another display's pbuffer");

    /* A pbuffer over the maximum, and attribute lists that are wrong. */
    int max_w = 0;
    glXGetFBConfigAttrib(dpy, config, GLX_MAX_PBUFFER_WIDTH, &max_w);
    const int huge[] = {GLX_PBUFFER_WIDTH, max_w + 1, GLX_PBUFFER_HEIGHT, 8, None};
    EXPECT_X(CHECK(glXCreatePbuffer(dpy, config, huge) == 0, "a pbuffer over the maximum"), BadAlloc,
             "a pbuffer over the maximum");
    const int pixels[] = {GLX_PBUFFER_WIDTH, 16384, GLX_PBUFFER_HEIGHT, 16384, None};
    EXPECT_X(glXCreatePbuffer(dpy, config, pixels), BadAlloc, "a pbuffer over the pixel limit");
    const int junk[] = {0x7777, 1, None};
    EXPECT_X(glXCreatePbuffer(dpy, config, junk), BadValue, "an unknown pbuffer attribute");
    PFNGLXCREATECONTEXTATTRIBSARBPROC create =
        (PFNGLXCREATECONTEXTATTRIBSARBPROC)glXGetProcAddress((const GLubyte *)"glXCreateContextAttribsARB");
    CHECK(create != NULL, "glXCreateContextAttribsARB");
    const int bad_attr[] = {0x7777, 1, None};
    EXPECT_X(CHECK(create(dpy, config, NULL, True, bad_attr) == NULL, "unknown attribute"), BadValue,
             "an unknown context attribute");
    const int gl3[] = {GLX_CONTEXT_MAJOR_VERSION_ARB, 3, GLX_CONTEXT_MINOR_VERSION_ARB, 0, None};
    EXPECT_X(CHECK(create(dpy, config, NULL, True, gl3) == NULL, "GL 3.0"), BadMatch, "GL 3.0");
    const int gl15[] = {GLX_CONTEXT_MAJOR_VERSION_ARB, 1, GLX_CONTEXT_MINOR_VERSION_ARB, 5, None};
    GLXContext ok15 = create(dpy, config, NULL, True, gl15);
    CHECK(ok15 != NULL, "GL 1.5 is offered");
    EXPECT_X(glXCreateNewContext(dpy, (GLXFBConfig)&n, GLX_RGBA_TYPE, NULL, True), GLX_ERROR(GLXBadFBConfig),
             "a config that is none");
    EXPECT_X(CHECK(!glXMakeContextCurrent(dpy, pb, pb, NULL) && 1, "NULL context with a drawable"), BadMatch,
             "a NULL context with a drawable");

    /* A context current on another thread. */
    busy = glXCreateNewContext(dpy, config, GLX_RGBA_TYPE, NULL, True);
    busy_pb = glXCreatePbuffer(dpy, config, pb_attribs);
    XSync(dpy, False);
    pthread_barrier_init(&barrier, NULL, 2);
    pthread_t t;
    pthread_create(&t, NULL, hold, NULL);
    pthread_barrier_wait(&barrier);
    EXPECT_X(CHECK(!glXMakeContextCurrent(dpy, pb, pb, busy), "current elsewhere"), BadAccess,
             "a context current on another thread");
    pthread_barrier_wait(&barrier);
    pthread_join(t, NULL);
    CHECK(glXMakeContextCurrent(dpy, pb, pb, busy), "free once the other thread let go");
    glXMakeCurrent(dpy, None, NULL);

    /* EGL's errors. */
    EGLDisplay ed = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    CHECK(!eglChooseConfig(ed, NULL, NULL, 0, &n) && eglGetError() == EGL_NOT_INITIALIZED, "not initialised");
    eglInitialize(ed, NULL, NULL);
    CHECK(!eglCreateContext(ed, NULL, EGL_NO_CONTEXT, NULL) && eglGetError() == EGL_BAD_MATCH,
          "no API bound: EGL_BAD_MATCH");
    eglBindAPI(EGL_OPENGL_API);
    EGLConfig ec;
    const EGLint ea[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    eglChooseConfig(ed, ea, &ec, 1, &n);
    const EGLint bad[] = {0x7777, 1, EGL_NONE};
    CHECK(!eglChooseConfig(ed, bad, &ec, 1, &n) && eglGetError() == EGL_BAD_ATTRIBUTE, "an unknown config attribute");
    eglChooseConfig(ed, ea, &ec, 1, &n);
    const EGLint big[] = {EGL_WIDTH, 100000, EGL_HEIGHT, 100000, EGL_NONE};
    CHECK(eglCreatePbufferSurface(ed, ec, big) == EGL_NO_SURFACE && eglGetError() == EGL_BAD_ALLOC,
          "a pbuffer over the maximum: EGL_BAD_ALLOC");
    CHECK(eglCreatePbufferSurface(ed, ec, bad) == EGL_NO_SURFACE && eglGetError() == EGL_BAD_ATTRIBUTE,
          "an unknown pbuffer attribute");
    const EGLint es[] = {EGL_CONTEXT_MAJOR_VERSION, 2, EGL_NONE};
    CHECK(eglCreateContext(ed, ec, EGL_NO_CONTEXT, es) == EGL_NO_CONTEXT && eglGetError() == EGL_BAD_MATCH,
          "GL 2.0: EGL_BAD_MATCH");
    const EGLint small[] = {EGL_WIDTH, 4, EGL_HEIGHT, 4, EGL_NONE};
    EGLSurface es1 = eglCreatePbufferSurface(ed, ec, small);
    EGLContext ectx = eglCreateContext(ed, ec, EGL_NO_CONTEXT, NULL);
    eglDestroyContext(ed, ectx);
    CHECK(!eglMakeCurrent(ed, es1, es1, ectx) && eglGetError() == EGL_BAD_CONTEXT, "a destroyed EGL context");
    EGLDisplay xd = eglGetPlatformDisplay(EGL_PLATFORM_X11_KHR, dpy, NULL);
    eglInitialize(xd, NULL, NULL);
    EGLConfig xc;
    eglChooseConfig(xd, ea, &xc, 1, &n);
    EGLContext xctx = eglCreateContext(xd, xc, EGL_NO_CONTEXT, NULL);
    CHECK(!eglMakeCurrent(xd, es1, es1, xctx) && eglGetError() == EGL_BAD_SURFACE, "another display's surface");
    CHECK(!eglMakeCurrent((EGLDisplay)&n, es1, es1, xctx) && eglGetError() == EGL_BAD_DISPLAY, "a display that is none");
    CHECK(eglGetError() == EGL_SUCCESS, "eglGetError resets");
    eglTerminate(xd);
    eglTerminate(ed);
    XCloseDisplay(other);
    XCloseDisplay(dpy);
    return finish("bad_use");
}
