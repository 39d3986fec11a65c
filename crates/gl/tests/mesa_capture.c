/*
 * mesa_capture.c: an LD_PRELOAD shim that makes an unmodified GLUT program running on Mesa
 * write the frame illum-gl would write, so that the two can be compared pixel by pixel.
 *
 * It follows illum-gl's GLUT rules (crates/gl/src/glut.rs): frame N (ILLUM_FRAME, default 1)
 * is complete at glutSwapBuffers in a double-buffered window, or at the end of a display
 * callback that called glFlush or glFinish in a single-buffered one; it is read with
 * glReadPixels, written as a binary PPM to ILLUM_OUTPUT, and the process exits with status 0.
 * glutGet(GLUT_ELAPSED_TIME) returns illum's virtual time (1000/60 ms per displayed frame).
 * Nothing is drawn differently: the shim only reads back what Mesa drew.
 *
 * Build: cc -shared -fPIC -o libmesa_capture.so mesa_capture.c -ldl
 */
#define _GNU_SOURCE
#include <GL/freeglut.h>
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>

static unsigned int display_mode;
static int frames_done;
static int in_display;
static int flushed;
static double clock_ms;
static void (*user_display)(void);

static void *next(const char *name)
{
    void *f = dlsym(RTLD_NEXT, name);
    if (!f) {
        fprintf(stderr, "mesa_capture: %s not found\n", name);
        exit(3);
    }
    return f;
}

static int target_frame(void)
{
    const char *s = getenv("ILLUM_FRAME");
    int n = s ? atoi(s) : 1;
    return n >= 1 ? n : 1;
}

static void write_frame(void)
{
    const char *path = getenv("ILLUM_OUTPUT");
    GLint vp[4];
    int w = glutGet(GLUT_WINDOW_WIDTH), h = glutGet(GLUT_WINDOW_HEIGHT);
    (void)vp;
    unsigned char *rgb = malloc((size_t)w * (size_t)h * 3);
    FILE *f = path ? fopen(path, "wb") : NULL;
    if (!rgb || !f) {
        fprintf(stderr, "mesa_capture: cannot write %s\n", path ? path : "(ILLUM_OUTPUT unset)");
        exit(4);
    }
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb);
    fprintf(f, "P6\n%d %d\n255\n", w, h);
    for (int y = h - 1; y >= 0; y--)
        fwrite(rgb + (size_t)y * (size_t)w * 3, 1, (size_t)w * 3, f);
    if (fclose(f) != 0) {
        fprintf(stderr, "mesa_capture: error writing %s\n", path);
        exit(4);
    }
    free(rgb);
    exit(0);
}

static void frame_completed(void)
{
    if (++frames_done == target_frame())
        write_frame();
}

void glutInitDisplayMode(unsigned int mode)
{
    display_mode = mode;
    ((void (*)(unsigned int))next("glutInitDisplayMode"))(mode);
}

void glutSwapBuffers(void)
{
    if (display_mode & GLUT_DOUBLE)
        frame_completed();
    ((void (*)(void))next("glutSwapBuffers"))();
}

void glFlush(void)
{
    ((void (*)(void))next("glFlush"))();
    if (in_display)
        flushed = 1;
}

void glFinish(void)
{
    ((void (*)(void))next("glFinish"))();
    if (in_display)
        flushed = 1;
}

static void display_wrapper(void)
{
    in_display = 1;
    flushed = 0;
    user_display();
    in_display = 0;
    clock_ms += 1000.0 / 60.0;
    if (!(display_mode & GLUT_DOUBLE) && flushed)
        frame_completed();
}

void glutDisplayFunc(void (*f)(void))
{
    user_display = f;
    ((void (*)(void (*)(void)))next("glutDisplayFunc"))(f ? display_wrapper : NULL);
}

int glutGet(GLenum what)
{
    if (what == GLUT_ELAPSED_TIME)
        return (int)clock_ms;
    return ((int (*)(GLenum))next("glutGet"))(what);
}
