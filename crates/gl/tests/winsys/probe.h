/*
 * probe.h: the scene every window-system test program draws, and its checks.
 *
 * The scene: cleared to (0, 0, 0.5), a quad over the middle half of the view facing the
 * default light 0 with the default material, so its colour is the global ambient 0.2 x 0.2
 * plus the diffuse 0.8 x 1 = 0.84, stored as 214 in 8 bits; the clear colour is 128 blue.
 */
#include <GL/gl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures;

#define CHECK(cond, ...)                                   \
    do {                                                   \
        if (!(cond)) {                                     \
            printf("FAIL %s:%d: ", __FILE__, __LINE__);    \
            printf(__VA_ARGS__);                           \
            printf("\n");                                  \
            failures++;                                    \
        }                                                  \
    } while (0)

static void draw_scene_colour(float r, float g, float b)
{
    glClearColor(r, g, b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_DEPTH_TEST);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glNormal3f(0.0f, 0.0f, 1.0f);
    glBegin(GL_QUADS);
    glVertex3f(-0.5f, -0.5f, 0.0f);
    glVertex3f(0.5f, -0.5f, 0.0f);
    glVertex3f(0.5f, 0.5f, 0.0f);
    glVertex3f(-0.5f, 0.5f, 0.0f);
    glEnd();
}

static void draw_scene(void) { draw_scene_colour(0.0f, 0.0f, 0.5f); }

static void check_rgb(const char *what, const unsigned char *px, int r, int g, int b)
{
    CHECK(px[0] == r && px[1] == g && px[2] == b, "%s: (%d, %d, %d), expected (%d, %d, %d)", what, px[0], px[1],
          px[2], r, g, b);
}

/* The scene's centre and corner as glReadPixels reads them from the read buffer. */
static void check_scene(const char *what, int w, int h)
{
    unsigned char px[4];
    char label[256];
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(w / 2, h / 2, 1, 1, GL_RGB, GL_UNSIGNED_BYTE, px);
    snprintf(label, sizeof label, "%s centre", what);
    check_rgb(label, px, 214, 214, 214);
    glReadPixels(1, 1, 1, 1, GL_RGB, GL_UNSIGNED_BYTE, px);
    snprintf(label, sizeof label, "%s corner", what);
    check_rgb(label, px, 0, 0, 128);
    CHECK(glGetError() == GL_NO_ERROR, "%s: a GL error", what);
}

static int finish(const char *name)
{
    if (failures) {
        printf("%s: %d failure(s)\n", name, failures);
        return 1;
    }
    printf("%s: ok\n", name);
    return 0;
}
