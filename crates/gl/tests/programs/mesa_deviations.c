/* Where Mesa and the specification part: each check reads lit colours back through feedback
 * mode (or the material through glGetMaterialfv) and prints one line, name then values. The
 * conformance test holds illum-gl's lines to the values GL 2.1 gives (docs/conformance.md,
 * "Mesa's deviations") and reports Mesa's. Light 0 is a spotlight at (0, 0, 2) pointing down -z
 * with ambient 0.1; the material is GL's default (ambient 0.2, diffuse 0.8); global ambient 0.2. */
#define GL_GLEXT_PROTOTYPES
#define NAME "mesa_deviations"
#define WIDTH 8
#define HEIGHT 8
#include "common.h"

static GLfloat fb[64];

static void lit_point(const char *name, float x, float y, float z)
{
    glFeedbackBuffer(64, GL_3D_COLOR, fb);
    glRenderMode(GL_FEEDBACK);
    glBegin(GL_POINTS);
    glNormal3f(0.0f, 0.0f, 1.0f);
    glVertex3f(x, y, z);
    glEnd();
    int n = glRenderMode(GL_RENDER);
    printf("%s: %d %.4f %.4f %.4f\n", name, n, fb[4], fb[5], fb[6]);
}

static void setup(void)
{
    glMatrixMode(GL_PROJECTION);
    glOrtho(-2.0, 2.0, -2.0, 2.0, -10.0, 10.0);
    glMatrixMode(GL_MODELVIEW);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    light4(GL_LIGHT0, GL_AMBIENT, 0.1f, 0.1f, 0.1f, 1.0f);
    light4(GL_LIGHT0, GL_POSITION, 0.0f, 0.0f, 2.0f, 1.0f);
    GLfloat dir[3] = {0.0f, 0.0f, -1.0f};
    glLightfv(GL_LIGHT0, GL_SPOT_DIRECTION, dir);

    /* 1. Cut-off 0 and a vertex on the axis: spot direction . light-to-vertex = 1 >= cos 0. */
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 0.0f);
    lit_point("cutoff_0_on_axis", 0.0f, 0.0f, 0.0f);
    /* 2. Cut-off 90, exponent 0, a vertex behind the light: the clamped dot product 0 is >=
     *    cos 90 = 0, and 0^0 = 1, so the light's ambient term counts. */
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 90.0f);
    lit_point("cutoff_90_behind", 0.0f, 0.0f, 3.0f);
    glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 180.0f);

    /* 3. GL_COLOR_MATERIAL: the tracked parameters take the current colour when it is enabled,
     *    even though a glMaterial call came after the glColor. */
    GLfloat v[4];
    glColor4f(0.1f, 0.2f, 0.3f, 1.0f);
    material4(GL_FRONT_AND_BACK, GL_DIFFUSE, 0.9f, 0.9f, 0.9f, 1.0f);
    glEnable(GL_COLOR_MATERIAL);
    glGetMaterialfv(GL_FRONT, GL_DIFFUSE, v);
    printf("color_material_enable_diffuse: %.4f %.4f %.4f\n", v[0], v[1], v[2]);
    lit_point("color_material_enable_lit", 0.5f, 0.5f, 0.0f);
    glDisable(GL_COLOR_MATERIAL);

    /* 4. Texture borders (GL 1.5 §3.8.1): a 10x6 image with border 1 is an 8x4 image inside a
     *    one-texel border, and glGetTexLevelParameter reports width 10, height 6, border 1.
     *    Mesa's gallium drivers strip the border at glTexImage (StripTextureBorder): they keep
     *    the 8x4 inside, report border 0 and sample the border colour where GL samples the
     *    border texels. */
    static unsigned char img[10 * 6 * 4];
    GLint w, h, b;
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 10, 6, 1, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_WIDTH, &w);
    glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_HEIGHT, &h);
    glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_BORDER, &b);
    printf("texture_border: %d %d %d\n", w, h, b);

    /* 5. The colour sum saturates before fog (GL 1.5 §3.9: "the components of c are then
     *    clamped to [0, 1]"; fog, §3.10, follows). Primary 0.8 plus secondary 0.6 is 1.4,
     *    clamped to 1; fog with factor f = 0.5 towards black gives 0.5 (128). llvmpipe fogs the
     *    unclamped 1.4 and gives 0.7 (179). */
    glDisable(GL_LIGHTING);
    glEnable(GL_COLOR_SUM);
    glEnable(GL_FOG);
    GLfloat black[4] = {0, 0, 0, 1};
    glFogfv(GL_FOG_COLOR, black);
    glFogi(GL_FOG_MODE, GL_LINEAR);
    glFogf(GL_FOG_START, 0.0f);
    glFogf(GL_FOG_END, 2.0f);
    glFogi(GL_FOG_COORD_SRC, GL_FOG_COORD);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glColor3f(0.8f, 0.8f, 0.8f);
    glSecondaryColor3f(0.6f, 0.0f, 0.0f);
    glFogCoordf(1.0f);
    glRectf(-1.0f, -1.0f, 1.0f, 1.0f);
    GLubyte px[4];
    glReadPixels(4, 4, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
    printf("color_sum_then_fog: %d %d %d\n", px[0], px[1], px[2]);
    glDisable(GL_FOG);
    glDisable(GL_COLOR_SUM);
    printf("errors: 0x%x\n", glGetError());
}

static void draw(void) {}
