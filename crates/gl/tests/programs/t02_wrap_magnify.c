/* t02. Magnification (GL 1.5 §3.8.9) with GL_NEAREST and GL_LINEAR under every wrap mode:
 * texture coordinates from -0.6 to 1.6 over each quad, so that REPEAT, CLAMP (blending with
 * the border colour), CLAMP_TO_EDGE, CLAMP_TO_BORDER and MIRRORED_REPEAT show their edges.
 * The texture is a smooth 8x8 gradient; the last row repeats a 6x5 (non-power-of-two)
 * gradient and a luminance texture. */
#define NAME "t02_wrap_magnify"
#define WIDTH 192
#define HEIGHT 128
#include "common.h"
#include "texture.h"

static GLuint tex[3];

static void setup(void)
{
    unsigned char img[8 * 8 * 4], npot[6 * 5 * 4], lum[8 * 8];
    gradient_rgba(img, 8, 8);
    gradient_rgba(npot, 6, 5);
    for (int i = 0; i < 64; i++)
        lum[i] = img[4 * i] / 2 + img[4 * i + 1] / 2;
    const float border[4] = {1.0f, 0.5f, 0.0f, 1.0f};
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glGenTextures(3, tex);
    glBindTexture(GL_TEXTURE_2D, tex[0]);
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 8, 8, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glBindTexture(GL_TEXTURE_2D, tex[1]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 6, 5, 0, GL_RGBA, GL_UNSIGNED_BYTE, npot);
    glBindTexture(GL_TEXTURE_2D, tex[2]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, 8, 8, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE, lum);
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
}

static void draw(void)
{
    const GLint wraps[5] = {GL_REPEAT, GL_CLAMP, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_BORDER, GL_MIRRORED_REPEAT};
    for (int i = 0; i < 12; i++) {
        cell(i, 6, 2);
        GLint filter = (i % 2) ? GL_LINEAR : GL_NEAREST;
        int t = 0;
        GLint wrap = GL_REPEAT;
        if (i < 10) {
            wrap = wraps[i / 2];
        } else {
            t = i - 9;
        }
        glBindTexture(GL_TEXTURE_2D, tex[t]);
        params_2d(filter, filter, wrap, wrap);
        if (i >= 10)
            params_2d(GL_LINEAR, GL_LINEAR, GL_REPEAT, GL_MIRRORED_REPEAT);
        glRotatef(7.0f * (i % 4), 0, 0, 1);
        glScalef(0.75f, 0.75f, 1.0f);
        textured_quad(-0.6f, -0.6f, 1.6f, 1.6f, NULL);
    }
}
