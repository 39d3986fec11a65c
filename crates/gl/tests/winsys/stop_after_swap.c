/*
 * stop_after_swap.c: an LD_PRELOAD shim that freezes an unmodified GLX program (glxgears) at a
 * chosen frame, so that a test can capture its window through the X server (xwd). After the
 * Nth glXSwapBuffers (ILLUM_STOP_AFTER, default 1) it waits until the server has the frame,
 * writes the window's XID to the file ILLUM_STOP_FILE and sleeps until it is killed. Nothing is
 * drawn differently: the real glXSwapBuffers (illum's or Mesa's) runs first.
 *
 * Build: cc -shared -fPIC -o libstop_after_swap.so stop_after_swap.c -ldl -lX11
 */
#define _GNU_SOURCE
#include <GL/glx.h>
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

void glXSwapBuffers(Display *dpy, GLXDrawable drawable)
{
    static int swaps;
    static void (*real)(Display *, GLXDrawable);
    if (!real)
        real = (void (*)(Display *, GLXDrawable))dlsym(RTLD_NEXT, "glXSwapBuffers");
    real(dpy, drawable);
    const char *n = getenv("ILLUM_STOP_AFTER");
    if (++swaps < (n ? atoi(n) : 1))
        return;
    glXWaitGL();
    XSync(dpy, False);
    const char *path = getenv("ILLUM_STOP_FILE");
    char temp[4096];
    snprintf(temp, sizeof temp, "%s.tmp", path ? path : "");
    FILE *f = path ? fopen(temp, "w") : NULL;
    if (f) {
        fprintf(f, "0x%lx\n", (unsigned long)drawable);
        fclose(f);
        rename(temp, path); /* whole, or not there yet */
    }
    for (;;)
        pause();
}
