/* Teapots in many materials, in the Programming Guide's manner: a 3 x 3 grid of glutSolidTeapot
 * with brass-, plastic- and rubber-like materials, one directional light. */
#define NAME "teapots"
#define WIDTH 192
#define HEIGHT 144
#include "common.h"

static const float mats[9][10] = {
    /* ambient rgb, diffuse rgb, specular rgb, shininess */
    {0.33f, 0.22f, 0.03f, 0.78f, 0.57f, 0.11f, 0.99f, 0.94f, 0.81f, 28.0f},
    {0.21f, 0.13f, 0.05f, 0.71f, 0.43f, 0.18f, 0.39f, 0.27f, 0.17f, 26.0f},
    {0.25f, 0.25f, 0.25f, 0.40f, 0.40f, 0.40f, 0.77f, 0.77f, 0.77f, 77.0f},
    {0.0f, 0.0f, 0.0f, 0.50f, 0.0f, 0.0f, 0.70f, 0.60f, 0.60f, 32.0f},
    {0.0f, 0.1f, 0.06f, 0.0f, 0.51f, 0.51f, 0.50f, 0.50f, 0.50f, 32.0f},
    {0.0f, 0.0f, 0.0f, 0.10f, 0.35f, 0.10f, 0.45f, 0.55f, 0.45f, 32.0f},
    {0.02f, 0.02f, 0.02f, 0.01f, 0.01f, 0.01f, 0.40f, 0.40f, 0.40f, 10.0f},
    {0.05f, 0.0f, 0.0f, 0.50f, 0.40f, 0.40f, 0.70f, 0.04f, 0.04f, 10.0f},
    {0.05f, 0.05f, 0.0f, 0.50f, 0.50f, 0.40f, 0.70f, 0.70f, 0.04f, 10.0f},
};

static void setup(void)
{
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_NORMALIZE);
    light4(GL_LIGHT0, GL_POSITION, 0.0f, 3.0f, 3.0f, 0.0f);
    GLfloat model_ambient[] = {0.2f, 0.2f, 0.2f, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, model_ambient);
    glClearColor(0.5f, 0.5f, 0.5f, 1.0f);
}

static void draw(void)
{
    glViewport(0, 0, WIDTH, HEIGHT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(-6.0, 6.0, -4.5, 4.5, -10.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    for (int i = 0; i < 9; i++) {
        const float *m = mats[i];
        material4(GL_FRONT, GL_AMBIENT, m[0], m[1], m[2], 1.0f);
        material4(GL_FRONT, GL_DIFFUSE, m[3], m[4], m[5], 1.0f);
        material4(GL_FRONT, GL_SPECULAR, m[6], m[7], m[8], 1.0f);
        glMaterialf(GL_FRONT, GL_SHININESS, m[9]);
        glPushMatrix();
        glTranslatef(-4.0f + 4.0f * (i % 3), 3.0f - 3.0f * (i / 3), 0.0f);
        glRotatef(20.0f, 1.0f, 0.0f, 0.0f);
        glutSolidTeapot(1.2);
        glPopMatrix();
    }
}
