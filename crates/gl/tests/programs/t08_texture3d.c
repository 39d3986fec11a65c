/* t08. 3D textures (GL 1.5 §3.8.1, glTexImage3D and glTexSubImage3D): an 8x8x4 texture whose
 * slices differ in colour, drawn on quads whose r coordinate runs from -0.6 to 1.6 across
 * the quad (s and t vary too, with a rotation), so that each R wrap mode (REPEAT, CLAMP,
 * CLAMP_TO_EDGE, CLAMP_TO_BORDER, MIRRORED_REPEAT) shows its edges, with GL_NEAREST and
 * GL_LINEAR; a glTexSubImage3D replaces a 4x4x2 block. The last row minifies a mipmapped
 * 16x16x16 texture (levels of distinct colours) with each mipmap filter, tilted so that the
 * level of detail changes over the quad. */
#define NAME "t08_texture3d"
#define WIDTH 240
#define HEIGHT 144
#define GL_GLEXT_PROTOTYPES
#include "common.h"
#include "texture.h"
#include <GL/glext.h>

static GLuint tex[2];

static void setup(void)
{
    static unsigned char img[8 * 8 * 4 * 4], block[4 * 4 * 2 * 4], mip[16 * 16 * 16 * 4];
    for (int k = 0; k < 4; k++)
        for (int j = 0; j < 8; j++)
            for (int i = 0; i < 8; i++) {
                unsigned char *p = img + 4 * ((k * 8 + j) * 8 + i);
                p[0] = (unsigned char)(k == 0 || k == 3 ? 255 : 30 * i);
                p[1] = (unsigned char)(k == 1 || k == 3 ? 255 : 30 * j);
                p[2] = (unsigned char)(k == 2 ? 255 : 60 * k);
                p[3] = 255;
            }
    for (int n = 0; n < 4 * 4 * 2; n++) {
        block[4 * n] = (unsigned char)(n * 7);
        block[4 * n + 1] = 0;
        block[4 * n + 2] = (unsigned char)(255 - n * 5);
        block[4 * n + 3] = 255;
    }
    const float border[4] = {0.2f, 0.9f, 0.2f, 1.0f};
    glGenTextures(2, tex);
    glBindTexture(GL_TEXTURE_3D, tex[0]);
    glTexParameterfv(GL_TEXTURE_3D, GL_TEXTURE_BORDER_COLOR, border);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA8, 8, 8, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glTexSubImage3D(GL_TEXTURE_3D, 0, 3, 2, 1, 4, 4, 2, GL_RGBA, GL_UNSIGNED_BYTE, block);
    glBindTexture(GL_TEXTURE_3D, tex[1]);
    static const unsigned char level_colors[5][3] = {
        {255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}, {255, 0, 255}};
    for (int l = 0, n = 16; n >= 1; l++, n /= 2) {
        for (int t = 0; t < n * n * n; t++) {
            int i = t % n, j = (t / n) % n, k = t / (n * n);
            unsigned char *p = mip + 4 * t;
            int light = (i + j + k) % 2 ? 255 : 160;
            for (int c = 0; c < 3; c++)
                p[c] = (unsigned char)(level_colors[l][c] * light / 255);
            p[3] = 255;
        }
        glTexImage3D(GL_TEXTURE_3D, l, GL_RGBA, n, n, n, 0, GL_RGBA, GL_UNSIGNED_BYTE, mip);
    }
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, GL_REPEAT);
    glEnable(GL_TEXTURE_3D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
}

/* A quad over [-1, 1]^2 with (s, t, r) at its corners. */
static void quad3(const float str[4][3])
{
    const float xy[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    glBegin(GL_QUADS);
    for (int k = 0; k < 4; k++) {
        glTexCoord3fv(str[k]);
        glVertex2fv(xy[k]);
    }
    glEnd();
}

static void draw(void)
{
    const GLint wraps[5] = {GL_REPEAT, GL_CLAMP, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_BORDER, GL_MIRRORED_REPEAT};
    for (int i = 0; i < 10; i++) {
        cell(i, 5, 3);
        GLint filter = (i / 5) ? GL_LINEAR : GL_NEAREST;
        glBindTexture(GL_TEXTURE_3D, tex[0]);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_T, GL_REPEAT);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, wraps[i % 5]);
        glRotatef(6.0f * (i % 3), 0, 0, 1);
        glScalef(0.8f, 0.8f, 1.0f);
        const float str[4][3] = {{0.05f, 0.1f, -0.6f}, {0.95f, 0.0f, 1.6f}, {1.0f, 0.9f, 1.6f}, {0.0f, 1.1f, -0.6f}};
        quad3(str);
    }
    const GLint mins[5] = {GL_NEAREST_MIPMAP_NEAREST, GL_LINEAR_MIPMAP_NEAREST, GL_NEAREST_MIPMAP_LINEAR,
                           GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR};
    glBindTexture(GL_TEXTURE_3D, tex[1]);
    for (int i = 0; i < 5; i++) {
        cell(10 + i, 5, 3);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, mins[i]);
        glMatrixMode(GL_PROJECTION);
        glLoadIdentity();
        glFrustum(-0.5, 0.5, -0.5, 0.5, 1.0, 20.0);
        glMatrixMode(GL_MODELVIEW);
        glTranslatef(0.0f, 0.0f, -2.5f);
        glRotatef(-60.0f, 1, 0, 0);
        glScalef(1.2f, 3.0f, 1.0f);
        const float str[4][3] = {{0, 0, 0.1f}, {6, 0, 0.3f}, {6, 12, 2.7f}, {0, 12, 0.9f}};
        quad3(str);
    }
}
