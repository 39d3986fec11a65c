/* A lit sphere in the Programming Guide's manner: glutSolidSphere, a perspective view, one
 * positional white light and a red plastic material. */
#define NAME "lit_sphere"
#include "common.h"

static void setup(void)
{
    glClearColor(0.1f, 0.1f, 0.15f, 1.0f);
    glShadeModel(GL_SMOOTH);
    material4(GL_FRONT, GL_AMBIENT, 0.3f, 0.0f, 0.0f, 1.0f);
    material4(GL_FRONT, GL_DIFFUSE, 0.8f, 0.1f, 0.1f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.9f, 0.9f, 0.9f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 50.0f);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_DEPTH_TEST);
}

static void draw(void)
{
    glViewport(0, 0, WIDTH, HEIGHT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(40.0, (double)WIDTH / HEIGHT, 1.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(0.0, 1.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    light4(GL_LIGHT0, GL_POSITION, 2.0f, 3.0f, 4.0f, 1.0f);
    glutSolidSphere(1.3, 40, 32);
}
