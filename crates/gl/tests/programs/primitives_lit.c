/* Every polygon primitive, lit and smooth-shaded, with a normal per vertex so that the split
 * of quads, quad strips and polygons into triangles shows in the interpolation (llvmpipe splits
 * a quad into (v0, v1, v2), (v0, v2, v3)). */
#define NAME "primitives_lit"
#define HEIGHT 192
#include "common.h"

static void setup(void)
{
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_POSITION, 0.0f, 0.0f, 1.0f, 0.0f);
    material4(GL_FRONT_AND_BACK, GL_DIFFUSE, 0.9f, 0.6f, 0.3f, 1.0f);
}

static void v(float nx, float ny, float x, float y)
{
    float nz = sqrtf(fmaxf(0.0f, 1.0f - nx * nx - ny * ny));
    glNormal3f(nx, ny, nz);
    glVertex2f(x, y);
}

static void draw(void)
{
    static const GLenum modes[6] = {GL_TRIANGLES, GL_TRIANGLE_STRIP, GL_TRIANGLE_FAN, GL_QUADS, GL_QUAD_STRIP, GL_POLYGON};
    for (int row = 0; row < 6; row++) {
        glViewport(0, (5 - row) * HEIGHT / 6, WIDTH, HEIGHT / 6);
        glMatrixMode(GL_PROJECTION);
        glLoadIdentity();
        glOrtho(0.0, 4.0, 0.0, 1.0, -1.0, 1.0);
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity();
        glBegin(modes[row]);
        switch (modes[row]) {
        case GL_TRIANGLES:
            v(0.9f, 0.0f, 0.1f, 0.1f); v(0.0f, 0.9f, 1.8f, 0.2f); v(-0.6f, -0.6f, 0.9f, 0.9f);
            v(0.0f, 0.0f, 2.1f, 0.15f); v(0.8f, 0.3f, 3.9f, 0.1f); v(-0.3f, 0.8f, 3.0f, 0.95f);
            break;
        case GL_TRIANGLE_STRIP:
        case GL_QUAD_STRIP:
            for (int i = 0; i < 8; i++)
                v(0.8f * cosf(i * 1.7f), 0.8f * sinf(i * 1.3f), 0.1f + 0.54f * (i / 2) + 0.05f * (i % 2), i % 2 ? 0.92f : 0.08f);
            break;
        case GL_TRIANGLE_FAN:
            v(0.0f, 0.0f, 2.0f, 0.05f);
            for (int i = 1; i < 7; i++) {
                float a = 3.14159265f * (i - 1) / 5.0f;
                v(0.9f * cosf(a), 0.9f * sinf(a), 2.0f + 1.9f * cosf(a), 0.05f + 0.9f * sinf(a));
            }
            break;
        case GL_QUADS:
            v(0.9f, 0.0f, 0.1f, 0.1f); v(0.0f, 0.0f, 1.8f, 0.05f); v(-0.9f, 0.0f, 1.7f, 0.9f); v(0.0f, 0.9f, 0.2f, 0.95f);
            v(0.0f, -0.9f, 2.2f, 0.1f); v(0.6f, 0.6f, 3.9f, 0.2f); v(0.0f, 0.0f, 3.8f, 0.9f); v(-0.7f, 0.5f, 2.1f, 0.8f);
            break;
        default:
            for (int i = 0; i < 6; i++) {
                float a = 6.2831853f * i / 6.0f + 0.3f;
                v(0.9f * cosf(2.0f * a), 0.9f * sinf(2.0f * a), 2.0f + 1.8f * cosf(a), 0.5f + 0.45f * sinf(a));
            }
            break;
        }
        glEnd();
    }
}
