/* 9. Two-sided lighting: a sheet folded so that its back shows. Left one-sided (the back is lit
 * with the front material and the unflipped normal), right two-sided (n flipped, the BACK
 * material used). */
#define NAME "c09_two_sided"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, 0.3f, 0.4f, 1.0f, 0.0f);
    material4(GL_FRONT, GL_DIFFUSE, 0.9f, 0.6f, 0.1f, 1.0f);
    material4(GL_BACK, GL_DIFFUSE, 0.1f, 0.5f, 0.9f, 1.0f);
    material4(GL_BACK, GL_AMBIENT, 0.0f, 0.3f, 0.1f, 1.0f);
    material4(GL_FRONT_AND_BACK, GL_SPECULAR, 0.5f, 0.5f, 0.5f, 1.0f);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 16.0f);
}

static void sheet(void)
{
    /* A quad strip bent along a half cylinder about the y axis, seen from the side: the
     * inside (back faces for CCW order) faces the viewer on one half. */
    glBegin(GL_QUAD_STRIP);
    for (int i = 0; i <= 16; i++) {
        float a = 3.14159265f * i / 16.0f;
        float x = cosf(a), z = sinf(a);
        glNormal3f(x, 0.0f, z);
        glVertex3f(x, -0.8f, z);
        glVertex3f(x, 0.8f, z);
    }
    glEnd();
}

static void draw(void)
{
    for (int side = 0; side < 2; side++) {
        cell(side, 2, 1);
        glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, side);
        glRotatef(-150.0f, 0.0f, 1.0f, 0.0f);
        glRotatef(20.0f, 1.0f, 0.0f, 0.0f);
        sheet();
    }
}
