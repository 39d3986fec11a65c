/* osmesa.c: OSMesa renders the probe scene into the caller's buffer, in two formats, and gives
 * its depth buffer; bad requests are refused. */
#include <GL/osmesa.h>
#include "probe.h"

enum { W = 40, H = 30 };

int main(void)
{
    static unsigned char rgba[W * H * 4], bgr[W * H * 3];
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    CHECK(ctx != NULL, "OSMesaCreateContextExt");
    memset(rgba, 7, sizeof rgba);
    CHECK(OSMesaMakeCurrent(ctx, rgba, GL_UNSIGNED_BYTE, W, H), "OSMesaMakeCurrent");
    CHECK(OSMesaGetCurrentContext() == ctx, "current");
    unsigned char px[4];
    glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
    check_rgb("the buffer's contents before drawing", px, 7, 7, 7);
    GLint v = 0;
    OSMesaGetIntegerv(OSMESA_WIDTH, &v);
    CHECK(v == W, "OSMESA_WIDTH %d", v);
    OSMesaGetIntegerv(OSMESA_FORMAT, &v);
    CHECK(v == OSMESA_RGBA, "OSMESA_FORMAT 0x%x", v);
    draw_scene();
    glFinish();
    check_scene("osmesa rgba", W, H);
    /* Row 0 of the buffer is the bottom (OSMESA_Y_UP). */
    check_rgb("buffer centre", &rgba[((H / 2) * W + W / 2) * 4], 214, 214, 214);
    check_rgb("buffer corner", &rgba[0], 0, 0, 128);
    CHECK(rgba[3] == 255, "alpha %d", rgba[3]);
    GLint dw, dh, bytes;
    void *depth;
    CHECK(OSMesaGetDepthBuffer(ctx, &dw, &dh, &bytes, &depth) && dw == W && dh == H && bytes == 4, "depth buffer");
    unsigned int zc = ((unsigned int *)depth)[(H / 2) * W + W / 2], z0 = ((unsigned int *)depth)[0];
    CHECK(zc > 0x7ff00000u && zc < 0x80100000u, "depth at the quad 0x%x (0.5)", zc);
    CHECK(z0 == 0xffffffffu, "depth of the clear 0x%x", z0);
    GLint cw, ch, cf;
    void *cb;
    CHECK(OSMesaGetColorBuffer(ctx, &cw, &ch, &cf, &cb) && cb == rgba && cf == OSMESA_RGBA, "colour buffer");
    CHECK(OSMesaGetProcAddress("glVertex3f") == (OSMESAproc)glVertex3f, "OSMesaGetProcAddress(glVertex3f)");
    CHECK(OSMesaGetProcAddress("glNoSuchFunction") == NULL, "unknown names are NULL");

    /* A second context, BGR, sharing display lists with the first. */
    GLuint list = glGenLists(1);
    glNewList(list, GL_COMPILE);
    draw_scene();
    glEndList();
    OSMesaContext ctx2 = OSMesaCreateContext(OSMESA_BGR, ctx);
    CHECK(ctx2 != NULL, "OSMesaCreateContext(BGR)");
    CHECK(OSMesaMakeCurrent(ctx2, bgr, GL_UNSIGNED_BYTE, W, H), "make the BGR context current");
    glCallList(list);
    glFlush();
    unsigned char *c = &bgr[((H / 2) * W + W / 2) * 3];
    check_rgb("bgr centre (shared list)", c, 214, 214, 214);
    check_rgb("bgr corner (blue first)", &bgr[0], 128, 0, 0);

    /* Bad use: a type that does not go with the format, sizes out of range, bits that do not
     * exist. */
    CHECK(!OSMesaMakeCurrent(ctx2, bgr, GL_UNSIGNED_SHORT_5_6_5, W, H), "BGR with 5_6_5 refused");
    CHECK(!OSMesaMakeCurrent(ctx2, bgr, GL_UNSIGNED_BYTE, 0, H), "width 0 refused");
    CHECK(!OSMesaMakeCurrent(ctx2, bgr, GL_UNSIGNED_BYTE, 100000, 100000), "100000^2 refused");
    CHECK(OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 16, NULL) == NULL, "accumulation bits refused");
    CHECK(OSMesaCreateContext(OSMESA_COLOR_INDEX, NULL) == NULL, "colour index refused");
    OSMesaDestroyContext(ctx2);
    OSMesaDestroyContext(ctx);
    return finish("osmesa");
}
