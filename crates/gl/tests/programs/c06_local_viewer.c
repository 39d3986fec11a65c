/* 6. Infinite viewer (left, the default: v = (0, 0, 1)) against a local viewer (right: v from
 * the vertex to the eye) under a perspective view: the highlight moves. */
#define NAME "c06_local_viewer"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    material4(GL_FRONT, GL_DIFFUSE, 0.3f, 0.3f, 0.6f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 1.0f, 1.0f, 1.0f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 60.0f);
}

static void draw(void)
{
    for (int side = 0; side < 2; side++) {
        glViewport(side * WIDTH / 2, 0, WIDTH / 2, HEIGHT);
        glMatrixMode(GL_PROJECTION);
        glLoadIdentity();
        gluPerspective(50.0, 0.5 * WIDTH / HEIGHT, 0.5, 20.0);
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity();
        glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, side);
        light4(GL_LIGHT0, GL_POSITION, 1.5f, 1.0f, 1.0f, 0.0f);
        glTranslatef(0.0f, 0.0f, -2.5f);
        glRotatef(-60.0f, 1.0f, 0.0f, 0.0f);
        glScalef(1.2f, 1.2f, 1.2f);
        grid(24);
    }
}
