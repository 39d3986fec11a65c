/* 17a. The provoking vertex of every polygon primitive in flat shading (GL 2.1 Table 2.12):
 * the last vertex of each triangle, strip triangle, fan triangle, quad and quad-strip quad, the
 * first of a GL_POLYGON. Unlit, each vertex its own colour; left column GL_FLAT, right column
 * GL_SMOOTH for reference. Rows: triangles, strip, fan, quads, quad strip, polygon. */
#define NAME "c17_provoking_polygons"
#define HEIGHT 192
#include "common.h"

static const float colors[8][3] = {
    {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1}, {1, 0.5f, 0}, {0.5f, 0, 1},
};

static void vtx(int i, float x, float y)
{
    glColor3fv(colors[i % 8]);
    glVertex2f(x, y);
}

static void setup(void) {}

static void draw(void)
{
    static const GLenum modes[6] = {GL_TRIANGLES, GL_TRIANGLE_STRIP, GL_TRIANGLE_FAN, GL_QUADS, GL_QUAD_STRIP, GL_POLYGON};
    for (int row = 0; row < 6; row++)
        for (int col = 0; col < 2; col++) {
            glViewport(col * WIDTH / 2, (5 - row) * HEIGHT / 6, WIDTH / 2, HEIGHT / 6);
            glMatrixMode(GL_PROJECTION);
            glLoadIdentity();
            glOrtho(0.0, 4.0, 0.0, 1.0, -1.0, 1.0);
            glMatrixMode(GL_MODELVIEW);
            glLoadIdentity();
            glShadeModel(col == 0 ? GL_FLAT : GL_SMOOTH);
            glBegin(modes[row]);
            switch (modes[row]) {
            case GL_TRIANGLES:
                vtx(0, 0.1f, 0.1f); vtx(1, 1.8f, 0.2f); vtx(2, 0.9f, 0.9f);
                vtx(3, 2.1f, 0.15f); vtx(4, 3.9f, 0.1f); vtx(5, 3.0f, 0.95f);
                break;
            case GL_TRIANGLE_STRIP:
            case GL_QUAD_STRIP:
                for (int i = 0; i < 8; i++)
                    vtx(i, 0.1f + 0.54f * (i / 2) + 0.05f * (i % 2), i % 2 ? 0.92f : 0.08f);
                break;
            case GL_TRIANGLE_FAN:
                vtx(0, 2.0f, 0.05f);
                for (int i = 1; i < 7; i++) {
                    float a = 3.14159265f * (i - 1) / 5.0f;
                    vtx(i, 2.0f + 1.9f * cosf(a), 0.05f + 0.9f * sinf(a));
                }
                break;
            case GL_QUADS:
                vtx(0, 0.1f, 0.1f); vtx(1, 1.8f, 0.05f); vtx(2, 1.7f, 0.9f); vtx(3, 0.2f, 0.95f);
                vtx(4, 2.2f, 0.1f); vtx(5, 3.9f, 0.2f); vtx(6, 3.8f, 0.9f); vtx(7, 2.1f, 0.8f);
                break;
            default:
                for (int i = 0; i < 6; i++) {
                    float a = 6.2831853f * i / 6.0f + 0.3f;
                    vtx(i, 2.0f + 1.8f * cosf(a), 0.5f + 0.45f * sinf(a));
                }
                break;
            }
            glEnd();
        }
}
