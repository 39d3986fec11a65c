/* threads.c: two threads with two contexts render at once (EGL pbuffers on one display), each
 * its own colours, many frames each; a context current on one thread cannot be made current on
 * the other. Then a thread ends with its context current and its draws not yet flushed: the
 * context goes back for other threads with the frame drawn (at thread exit, after the thread's
 * own storage is gone: piglit's longprim aborted there). */
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <pthread.h>
#include "probe.h"

static EGLDisplay dpy;
static EGLConfig config;
static EGLContext contexts[3];
static pthread_barrier_t barrier;
static int thread_failures[2];
static EGLSurface leaver_surface;

/* Draws a frame to the end (so that this thread's rasterizer storage exists, and is destroyed
 * before the current context's), then draws another and ends without glFinish,
 * eglMakeCurrent(NO_CONTEXT) or any read-back. */
static void *leaver(void *arg)
{
    (void)arg;
    eglBindAPI(EGL_OPENGL_API);
    if (eglMakeCurrent(dpy, leaver_surface, leaver_surface, contexts[2])) {
        draw_scene_colour(0.0f, 0.0f, 0.25f);
        glFinish();
        draw_scene_colour(0.0f, 0.0f, 0.5f);
    }
    return NULL;
}

static void *render(void *arg)
{
    int i = (int)(long)arg;
    eglBindAPI(EGL_OPENGL_API);
    const EGLint pb_attribs[] = {EGL_WIDTH, 40 + 8 * i, EGL_HEIGHT, 30, EGL_NONE};
    EGLSurface pb = eglCreatePbufferSurface(dpy, config, pb_attribs);
    if (!eglMakeCurrent(dpy, pb, pb, contexts[i])) {
        thread_failures[i]++;
        return NULL;
    }
    pthread_barrier_wait(&barrier);
    /* Both contexts are current now: the other thread's cannot be made current here. */
    if (eglMakeCurrent(dpy, pb, pb, contexts[1 - i]) || eglGetError() != EGL_BAD_ACCESS)
        thread_failures[i]++;
    for (int frame = 0; frame < 200; frame++) {
        float blue = i ? 0.25f : 0.5f;
        draw_scene_colour(0.0f, 0.0f, blue);
        unsigned char px[4], corner[4];
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels((40 + 8 * i) / 2, 15, 1, 1, GL_RGB, GL_UNSIGNED_BYTE, px);
        glReadPixels(0, 0, 1, 1, GL_RGB, GL_UNSIGNED_BYTE, corner);
        if (px[0] != 214 || corner[2] != (i ? 64 : 128))
            thread_failures[i]++;
    }
    pthread_barrier_wait(&barrier);
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroySurface(dpy, pb);
    return NULL;
}

int main(void)
{
    dpy = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    CHECK(eglInitialize(dpy, NULL, NULL), "eglInitialize");
    eglBindAPI(EGL_OPENGL_API);
    const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint n = 0;
    CHECK(eglChooseConfig(dpy, attribs, &config, 1, &n) && n == 1, "eglChooseConfig");
    for (int i = 0; i < 3; i++)
        contexts[i] = eglCreateContext(dpy, config, EGL_NO_CONTEXT, NULL);
    pthread_barrier_init(&barrier, NULL, 2);
    pthread_t t[2];
    for (long i = 0; i < 2; i++)
        pthread_create(&t[i], NULL, render, (void *)i);
    for (int i = 0; i < 2; i++)
        pthread_join(t[i], NULL);
    CHECK(thread_failures[0] == 0 && thread_failures[1] == 0, "thread failures: %d, %d", thread_failures[0],
          thread_failures[1]);

    /* One band of the rasterizer: drawn on the calling thread, not the pool. */
    const EGLint leaver_attribs[] = {EGL_WIDTH, 16, EGL_HEIGHT, 8, EGL_NONE};
    leaver_surface = eglCreatePbufferSurface(dpy, config, leaver_attribs);
    pthread_t lt;
    pthread_create(&lt, NULL, leaver, NULL);
    pthread_join(lt, NULL);
    CHECK(eglMakeCurrent(dpy, leaver_surface, leaver_surface, contexts[2]),
          "the context of a thread that ended is free to be made current (error 0x%x)", eglGetError());
    unsigned char px[4], corner[4];
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(8, 4, 1, 1, GL_RGB, GL_UNSIGNED_BYTE, px);
    glReadPixels(0, 0, 1, 1, GL_RGB, GL_UNSIGNED_BYTE, corner);
    CHECK(px[0] == 214 && corner[2] == 128, "the ended thread's frame: centre red %d (want 214), corner blue %d (want 128)",
          px[0], corner[2]);
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglTerminate(dpy);
    return finish("threads");
}
