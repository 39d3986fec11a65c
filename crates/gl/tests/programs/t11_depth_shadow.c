/* t11. Depth textures and shadow comparison (ARB_depth_texture, ARB_shadow; GL 1.5 §3.8.14
 * of GL 1.4's additions): a 16x16 GL_DEPTH_COMPONENT texture of smoothly varying depths,
 * blended by its alpha over the grey-blue background under GL_MODULATE with a white fragment.
 *  - row 0: GL_TEXTURE_COMPARE_MODE GL_NONE with GL_DEPTH_TEXTURE_MODE LUMINANCE,
 *    INTENSITY and ALPHA (NEAREST and LINEAR), and a depth texture copied from the depth
 *    buffer with glCopyTexImage2D;
 *  - rows 1-2: GL_COMPARE_R_TO_TEXTURE with each GL_TEXTURE_COMPARE_FUNC, r running from
 *    -0.2 to 1.2 across each quad so that the comparison's edge crosses the depths, with
 *    GL_NEAREST (row 1) and GL_LINEAR (row 2, which filters the comparisons' results);
 *  - row 3: the comparison under each depth texture mode, and with a mipmapped depth
 *    texture. */
#define NAME "t11_depth_shadow"
#define WIDTH 256
#define HEIGHT 128
#define GL_GLEXT_PROTOTYPES
#include "common.h"
#include "texture.h"
#include <GL/glext.h>

#define N 16
static GLuint tex[3];

static void depth_image(float *d, int n)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            float x = (i + 0.5f) / n - 0.5f, y = (j + 0.5f) / n - 0.3f;
            d[j * n + i] = 0.15f + 0.6f * (x * x + y * y) * 2.0f + 0.2f * (float)j / n;
        }
}

static void setup(void)
{
    static float d[N * N];
    depth_image(d, N);
    glGenTextures(3, tex);
    glBindTexture(GL_TEXTURE_2D, tex[0]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT, N, N, 0, GL_DEPTH_COMPONENT, GL_FLOAT, d);
    glBindTexture(GL_TEXTURE_2D, tex[2]);
    for (int l = 0, n = N; n >= 1; l++, n /= 2) {
        depth_image(d, n);
        glTexImage2D(GL_TEXTURE_2D, l, GL_DEPTH_COMPONENT24, n, n, 0, GL_DEPTH_COMPONENT, GL_FLOAT, d);
    }
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glClearColor(0.25f, 0.3f, 0.45f, 1.0f);
}

static void quad(float r0, float r1)
{
    const float xy[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    const float st[4][3] = {{0, 0, r0}, {1, 0, r1}, {1, 1, r1}, {0, 1, r0}};
    glBegin(GL_QUADS);
    for (int k = 0; k < 4; k++) {
        glTexCoord3fv(st[k]);
        glVertex2fv(xy[k]);
    }
    glEnd();
}

static void draw(void)
{
    /* A depth texture from the depth buffer: a tilted quad's depths. */
    glViewport(0, 0, 32, 32);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glEnable(GL_DEPTH_TEST);
    glBegin(GL_TRIANGLES);
    glVertex3f(-1.0f, -1.0f, -0.8f);
    glVertex3f(1.0f, -1.0f, 0.2f);
    glVertex3f(0.0f, 1.0f, 0.9f);
    glEnd();
    glDisable(GL_DEPTH_TEST);
    glBindTexture(GL_TEXTURE_2D, tex[1]);
    glCopyTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT, 0, 0, 32, 32, 0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    glEnable(GL_TEXTURE_2D);
    glEnable(GL_BLEND);
    glColor3f(1.0f, 1.0f, 1.0f);
    const GLint modes[3] = {GL_LUMINANCE, GL_INTENSITY, GL_ALPHA};
    const GLenum funcs[8] = {GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
    for (int i = 0; i < 32; i++) {
        cell(i, 8, 4);
        int row = i / 8, col = i % 8;
        int t = 0;
        GLint filter = GL_NEAREST, min = GL_NEAREST, mode = GL_LUMINANCE, compare = GL_COMPARE_R_TO_TEXTURE;
        GLenum func = GL_LEQUAL;
        if (row == 0) {
            compare = GL_NONE;
            mode = modes[col % 3];
            filter = min = col < 3 ? GL_NEAREST : GL_LINEAR;
            if (col >= 6)
                t = 1;
        } else if (row < 3) {
            func = funcs[col];
            filter = min = row == 1 ? GL_NEAREST : GL_LINEAR;
        } else {
            mode = modes[col % 3];
            func = col < 3 ? GL_LESS : GL_GEQUAL;
            filter = min = (col % 2) ? GL_LINEAR : GL_NEAREST;
            if (col >= 6) {
                t = 2;
                min = col == 6 ? GL_NEAREST_MIPMAP_NEAREST : GL_LINEAR_MIPMAP_LINEAR;
            }
        }
        glBindTexture(GL_TEXTURE_2D, tex[t]);
        params_2d(min, filter, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_DEPTH_TEXTURE_MODE, mode);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, compare);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, func);
        glRotatef(5.0f * (i % 3), 0, 0, 1);
        glScalef(0.75f, 0.75f, 1.0f);
        if (t == 2)
            glScalef(0.5f, 0.5f, 1.0f);
        quad(-0.2f, 1.2f);
    }
    glDisable(GL_BLEND);
    glDisable(GL_TEXTURE_2D);
}
