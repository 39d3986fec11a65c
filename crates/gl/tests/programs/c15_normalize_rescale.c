/* 15. GL_NORMALIZE against GL_RESCALE_NORMAL under scaling. Top row, uniform scale 0.5 with unit
 * input normals: neither (the normals shrink with M^-T and the sphere darkens... here grows
 * brighter, being scaled by 2), RESCALE, NORMALIZE. Bottom row, the non-uniform scale (1, 0.4,
 * 1): neither, RESCALE (wrong: exact only for uniform scale), NORMALIZE. */
#define NAME "c15_normalize_rescale"
#include "common.h"

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, -0.6f, 0.7f, 0.8f, 0.0f);
    material4(GL_FRONT, GL_DIFFUSE, 0.5f, 0.5f, 0.7f, 1.0f);
    material4(GL_FRONT, GL_SPECULAR, 0.4f, 0.4f, 0.4f, 1.0f);
    glMaterialf(GL_FRONT, GL_SHININESS, 20.0f);
}

static void draw(void)
{
    for (int i = 0; i < 6; i++) {
        cell(i, 3, 2);
        glDisable(GL_NORMALIZE);
        glDisable(GL_RESCALE_NORMAL);
        if (i % 3 == 1)
            glEnable(GL_RESCALE_NORMAL);
        if (i % 3 == 2)
            glEnable(GL_NORMALIZE);
        if (i < 3)
            glScalef(0.5f, 0.5f, 0.5f);
        else
            glScalef(1.0f, 0.4f, 1.0f);
        glScalef(1.8f, 1.8f, 1.8f);
        glRotatef(30.0f, 0.0f, 0.0f, 1.0f);
        tetra_sphere(3);
    }
}
