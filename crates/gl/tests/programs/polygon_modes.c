/* glPolygonMode, culling and glFrontFace: a lit torus with the front faces filled and the back
 * faces drawn as lines (top left), back faces culled (top right), front faces culled (bottom
 * left), and with glFrontFace(GL_CW) and GL_POINT for the (now) front faces (bottom right). */
#define NAME "polygon_modes"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, 0.3f, 0.8f, 1.0f, 0.0f);
    material4(GL_FRONT_AND_BACK, GL_DIFFUSE, 0.8f, 0.8f, 0.3f, 1.0f);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    material4(GL_BACK, GL_DIFFUSE, 0.3f, 0.4f, 0.9f, 1.0f);
}

static void draw(void)
{
    for (int i = 0; i < 4; i++) {
        cell(i, 2, 2);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        glDisable(GL_CULL_FACE);
        glFrontFace(GL_CCW);
        switch (i) {
        case 0: glPolygonMode(GL_BACK, GL_LINE); break;
        case 1: glEnable(GL_CULL_FACE); glCullFace(GL_BACK); break;
        case 2: glEnable(GL_CULL_FACE); glCullFace(GL_FRONT); break;
        default: glFrontFace(GL_CW); glPolygonMode(GL_FRONT, GL_POINT); break;
        }
        glRotatef(-60.0f, 1.0f, 0.0f, 0.0f);
        glRotatef(20.0f, 0.0f, 1.0f, 0.0f);
        glutSolidTorus(0.3, 0.65, 10, 16);
    }
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glDisable(GL_CULL_FACE);
    glFrontFace(GL_CCW);
}
