/* The matrix commands: glFrustum and gluLookAt, glLoadMatrixf and glMultMatrixd, push and pop,
 * rotations about tilted axes and negative scales, gluPerspective with a wide field of view,
 * gluOrtho2D; a lit cube and cones under each. */
#define NAME "matrices"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_NORMALIZE);
    material4(GL_FRONT, GL_SPECULAR, 0.6f, 0.6f, 0.6f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 30.0f);
}

static void draw(void)
{
    int w = WIDTH / 2, h = HEIGHT / 2;
    /* Top left: glFrustum and gluLookAt. */
    glViewport(0, h, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-0.5, 0.5, -0.5, 0.5, 1.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(2.0, 1.5, 2.5, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    glutSolidCube(1.0);
    /* Top right: glLoadMatrixf of a projection and glMultMatrixd of a shear. */
    glViewport(w, h, w, h);
    glMatrixMode(GL_PROJECTION);
    GLfloat ortho[16] = {0.8f, 0, 0, 0, 0, 0.8f, 0, 0, 0, 0, -0.2f, 0, 0, 0, 0, 1};
    glLoadMatrixf(ortho);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    GLdouble shear[16] = {1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    glMultMatrixd(shear);
    glRotated(35.0, 1.0, 1.0, 0.0);
    glutSolidCube(0.9);
    /* Bottom left: push and pop, tilted rotations, a negative scale. */
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(80.0, 1.0, 0.5, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glTranslatef(0.0f, 0.0f, -2.5f);
    for (int i = 0; i < 3; i++) {
        glPushMatrix();
        glRotatef(120.0f * i, 0.3f, 0.2f, 1.0f);
        glTranslatef(0.0f, 0.8f, 0.0f);
        glScalef(1.0f, -1.0f, 1.0f);
        glutSolidCone(0.3, 0.7, 10, 2);
        glPopMatrix();
    }
    /* Bottom right: gluOrtho2D. */
    glViewport(w, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluOrtho2D(-2.0, 2.0, -2.0, 2.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glRotatef(25.0f, 0.0f, 0.0f, 1.0f);
    glRotatef(25.0f, 1.0f, 0.0f, 0.0f);
    glScalef(1.5f, 1.5f, 0.5f);
    glutSolidCube(1.0);
}
