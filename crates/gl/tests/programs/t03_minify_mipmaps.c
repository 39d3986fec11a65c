/* t03. Minification (GL 1.5 §3.8.8): a 64x64 texture with seven explicit mipmap levels, each
 * a checkerboard in its own colours so that the level chosen shows, on floors receding in a
 * perspective view, under each of the six minification filters (LINEAR magnification). The
 * level of detail comes from the texture coordinates' differences over each 2x2 quad. */
#define NAME "t03_minify_mipmaps"
#define WIDTH 192
#define HEIGHT 128
#include "common.h"
#include "texture.h"

static void setup(void)
{
    const unsigned char colors[7][2][3] = {
        {{255, 255, 255}, {40, 40, 40}},   {{255, 60, 60}, {60, 20, 20}},   {{60, 255, 60}, {20, 60, 20}},
        {{60, 60, 255}, {20, 20, 60}},     {{255, 255, 60}, {60, 60, 20}},  {{255, 60, 255}, {60, 20, 60}},
        {{60, 255, 255}, {20, 60, 60}},
    };
    static unsigned char img[64 * 64 * 4];
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (int level = 0, n = 64; n >= 1; level++, n /= 2) {
        checker_rgba(img, n, n >= 4 ? 2 : 1, colors[level][0], colors[level][1]);
        glTexImage2D(GL_TEXTURE_2D, level, GL_RGBA, n, n, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    }
    glEnable(GL_TEXTURE_2D);
    glEnable(GL_DEPTH_TEST);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
}

static void draw(void)
{
    const GLint filters[6] = {GL_NEAREST, GL_LINEAR, GL_NEAREST_MIPMAP_NEAREST, GL_LINEAR_MIPMAP_NEAREST,
                              GL_NEAREST_MIPMAP_LINEAR, GL_LINEAR_MIPMAP_LINEAR};
    for (int i = 0; i < 6; i++) {
        glViewport((i % 3) * 64, (1 - i / 3) * 64, 64, 64);
        glMatrixMode(GL_PROJECTION);
        glLoadIdentity();
        glFrustum(-0.5, 0.5, -0.5, 0.5, 1.0, 30.0);
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity();
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filters[i]);
        glTranslatef(0.0f, -0.6f, -1.2f);
        glRotatef(-75.0f + 3.0f * i, 1, 0, 0);
        glRotatef(8.0f, 0, 0, 1);
        glBegin(GL_QUADS);
        glTexCoord2f(0, 0);
        glVertex3f(-1.0f, 0.0f, 0.0f);
        glTexCoord2f(6, 0);
        glVertex3f(1.0f, 0.0f, 0.0f);
        glTexCoord2f(6, 13);
        glVertex3f(1.0f, 13.0f, 0.0f);
        glTexCoord2f(0, 13);
        glVertex3f(-1.0f, 13.0f, 0.0f);
        glEnd();
    }
}
