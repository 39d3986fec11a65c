/* t04. Cube maps (GL 1.3, §3.8.6): six faces in distinct colours with a grid, looked up by
 * GL_REFLECTION_MAP and GL_NORMAL_MAP coordinate generation on spheres and by explicit
 * (s, t, r) on a cube's faces, with LINEAR filtering and with trilinear mipmaps (whose λ
 * llvmpipe takes per pixel on each pixel's face). Coordinates chosen so that no direction
 * lies exactly on a cube edge. */
#define NAME "t04_cube_map"
#define WIDTH 192
#define HEIGHT 128
#include "common.h"
#include "texture.h"

static void face_image(unsigned char *img, int n, int face)
{
    const unsigned char base[6][3] = {{230, 60, 60}, {60, 230, 230}, {60, 230, 60}, {230, 60, 230}, {60, 60, 230}, {230, 230, 60}};
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            unsigned char *p = img + 4 * (j * n + i);
            int line = (i % 8 == 0) || (j % 8 == 0);
            for (int c = 0; c < 3; c++)
                p[c] = line ? 255 - base[face][c] / 2 : (unsigned char)(base[face][c] * (16 + i + j) / (16 + 2 * n));
            p[3] = 255;
        }
}

static GLuint tex[2];

static void setup(void)
{
    static unsigned char img[32 * 32 * 4];
    glGenTextures(2, tex);
    for (int t = 0; t < 2; t++) {
        glBindTexture(GL_TEXTURE_CUBE_MAP, tex[t]);
        for (int face = 0; face < 6; face++)
            for (int level = 0, n = 32; n >= 1; level++, n /= 2) {
                face_image(img, n, (face + level) % 6);
                glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + face, level, GL_RGBA, n, n, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
                if (t == 0)
                    break;
            }
        glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, t ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
        glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    glEnable(GL_TEXTURE_CUBE_MAP);
    glEnable(GL_DEPTH_TEST);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
}

static void draw(void)
{
    for (int i = 0; i < 6; i++) {
        cell(i, 3, 2);
        glBindTexture(GL_TEXTURE_CUBE_MAP, tex[i / 3]);
        glRotatef(23.0f + 11.0f * i, 0.3f, 1.0f, 0.1f);
        glRotatef(17.0f, 1, 0, 0);
        /* Generated directions come from each implementation's own vertex arithmetic, which
         * differs in the last bits: near a cube corner, where three faces meet, a pixel may
         * pick either face. Small spheres keep those few. */
        if (i % 3 == 2 || i == 3) {
            /* A cube whose corners are its own texture coordinates. */
            glScalef(0.55f, 0.55f, 0.55f);
            static const float n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
            glBegin(GL_QUADS);
            for (int f = 0; f < 6; f++) {
                float u[3] = {n[f][1], n[f][2], n[f][0]}, v[3];
                v[0] = n[f][1] * u[2] - n[f][2] * u[1];
                v[1] = n[f][2] * u[0] - n[f][0] * u[2];
                v[2] = n[f][0] * u[1] - n[f][1] * u[0];
                const float sgn[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
                for (int k = 0; k < 4; k++) {
                    float p[3];
                    for (int c = 0; c < 3; c++)
                        p[c] = n[f][c] + 0.93f * (sgn[k][0] * u[c] + sgn[k][1] * v[c]);
                    glTexCoord3fv(p);
                    glVertex3fv(p);
                }
            }
            glEnd();
        } else {
            GLint mode = (i == 1) ? GL_NORMAL_MAP : GL_REFLECTION_MAP;
            glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, mode);
            glTexGeni(GL_T, GL_TEXTURE_GEN_MODE, mode);
            glTexGeni(GL_R, GL_TEXTURE_GEN_MODE, mode);
            glEnable(GL_TEXTURE_GEN_S);
            glEnable(GL_TEXTURE_GEN_T);
            glEnable(GL_TEXTURE_GEN_R);
            glScalef(0.6f, 0.6f, 0.6f);
            tetra_sphere(4);
            glDisable(GL_TEXTURE_GEN_S);
            glDisable(GL_TEXTURE_GEN_T);
            glDisable(GL_TEXTURE_GEN_R);
        }
    }
}
