/* GLUT's solids, lit, in GL_SMOOTH and GL_FLAT: sphere, cube, torus and cone (freeglut 3's
 * tessellation), rotated so that every side shows. */
#define NAME "solid_shapes"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, 0.5f, 1.0f, 1.0f, 0.0f);
    material4(GL_FRONT, GL_DIFFUSE, 0.3f, 0.7f, 0.4f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.5f, 0.5f, 0.5f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 20.0f);
}

static void draw(void)
{
    for (int i = 0; i < 4; i++) {
        cell(i, 2, 2);
        glShadeModel(i % 2 ? GL_FLAT : GL_SMOOTH);
        glRotatef(30.0f, 1.0f, 0.0f, 0.0f);
        glRotatef(-40.0f + 25.0f * i, 0.0f, 1.0f, 0.0f);
        switch (i) {
        case 0: glutSolidSphere(0.9, 16, 12); break;
        case 1: glutSolidCube(1.1); break;
        case 2: glutSolidTorus(0.25, 0.7, 12, 20); break;
        default:
            glTranslatef(0.0f, 0.0f, -0.6f);
            glutSolidCone(0.7, 1.4, 14, 4);
            break;
        }
    }
}
