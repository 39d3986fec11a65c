/* GLUT's wire frames, unlit: sphere, cube, torus and cone as lines (compared allowing a
 * one-pixel shift, as line rasterizers may differ by one pixel). */
#define NAME "wire_shapes"
#include "common.h"

static void setup(void)
{
    glClearColor(0.0f, 0.0f, 0.2f, 1.0f);
}

static void draw(void)
{
    for (int i = 0; i < 4; i++) {
        cell(i, 2, 2);
        glColor3f(i == 1 ? 1.0f : 0.4f, i == 2 ? 0.5f : 1.0f, i == 0 ? 1.0f : 0.6f);
        glRotatef(30.0f, 1.0f, 0.0f, 0.0f);
        glRotatef(-40.0f + 25.0f * i, 0.0f, 1.0f, 0.0f);
        switch (i) {
        case 0: glutWireSphere(0.9, 12, 8); break;
        case 1: glutWireCube(1.1); break;
        case 2: glutWireTorus(0.25, 0.7, 8, 12); break;
        default:
            glTranslatef(0.0f, 0.0f, -0.6f);
            glutWireCone(0.7, 1.4, 10, 3);
            break;
        }
    }
}
