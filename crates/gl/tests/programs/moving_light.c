/* A moving light in the Programming Guide's manner: the light turns about the object, 30
 * degrees a frame; its position is set under a rotation that does not move the object. The
 * idle callback asks for the next frame; the angle advances once per displayed frame (not per
 * timer tick, which real time would make depend on the machine's load). The test takes frame 4
 * (ILLUM_FRAME=4). */
#define NAME "moving_light"
#include "common.h"

static int spin;

static void idle(void)
{
    glutPostRedisplay();
}

static void setup(void)
{
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_DEPTH_TEST);
    material4(GL_FRONT, GL_SPECULAR, 0.7f, 0.7f, 0.7f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 40.0f);
    glutIdleFunc(idle);
}

static void draw(void)
{
    glViewport(0, 0, WIDTH, HEIGHT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(40.0, 1.0, 1.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glTranslatef(0.0f, 0.0f, -5.0f);
    glPushMatrix();
    glRotated((double)spin, 1.0, 0.0, 0.0);
    light4(GL_LIGHT0, GL_POSITION, 0.0f, 0.0f, 1.5f, 1.0f);
    glPopMatrix();
    glutSolidTorus(0.275, 0.85, 16, 32);
    spin = (spin + 30) % 360;
}
