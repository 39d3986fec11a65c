/* Depth state: glClearDepth(0) with GL_GREATER (the farther wins), glDepthRange(0.5, 1) with
 * GL_LESS, glDepthMask(GL_FALSE) (nothing written, so later draws are not hidden), and the
 * depth test off (the last drawn wins); a clear colour; two interpenetrating spheres in each
 * cell. */
#define NAME "depth_and_clear"
#include "common.h"

static void setup(void)
{
    glClearColor(0.3f, 0.2f, 0.1f, 1.0f);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
}

static void pair(void)
{
    glPushMatrix();
    glTranslatef(-0.25f, 0.0f, 0.0f);
    material4(GL_FRONT, GL_DIFFUSE, 0.9f, 0.2f, 0.2f, 1.0f);
    glutSolidSphere(0.6, 20, 14);
    glTranslatef(0.5f, 0.0f, 0.2f);
    material4(GL_FRONT, GL_DIFFUSE, 0.2f, 0.9f, 0.3f, 1.0f);
    glutSolidSphere(0.6, 20, 14);
    glPopMatrix();
}

static void draw(void)
{
    for (int i = 0; i < 4; i++) {
        cell(i, 2, 2);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthRange(0.0, 1.0);
        glDepthMask(GL_TRUE);
        switch (i) {
        case 0:
            glClearDepth(0.0);
            glClear(GL_DEPTH_BUFFER_BIT);
            glDepthFunc(GL_GREATER);
            break;
        case 1: glDepthRange(0.5, 1.0); break;
        case 2: glDepthMask(GL_FALSE); break;
        default: glDisable(GL_DEPTH_TEST); break;
        }
        pair();
        glClearDepth(1.0);
        glDepthMask(GL_TRUE);
        glClear(GL_DEPTH_BUFFER_BIT);
    }
}
