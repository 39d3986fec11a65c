/* send_events.c: sends a GLUT window (found by its title, argv[1]) the events of the event-loop
 * test with XSendEvent: keys, a special key, buttons, motion with and without a button, the
 * pointer entering, a right-button press and release over the first entry of its menu, a
 * resize, and finally 'q'. */
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/keysym.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static Display *dpy;
static Window win, root;

static Window find(Window w, const char *name)
{
    char *n = NULL;
    if (XFetchName(dpy, w, &n) && n && strcmp(n, name) == 0) {
        XFree(n);
        return w;
    }
    if (n)
        XFree(n);
    Window r, p, *kids = NULL;
    unsigned int count = 0;
    Window found = 0;
    if (XQueryTree(dpy, w, &r, &p, &kids, &count)) {
        for (unsigned int i = 0; i < count && !found; i++)
            found = find(kids[i], name);
        if (kids)
            XFree(kids);
    }
    return found;
}

static void send(XEvent *ev, long mask)
{
    ev->xany.display = dpy;
    ev->xany.window = win;
    XSendEvent(dpy, win, True, mask, ev);
    XFlush(dpy);
    usleep(30000);
}

static void key(KeySym sym, int press, unsigned int state)
{
    XEvent ev = {0};
    ev.type = press ? KeyPress : KeyRelease;
    ev.xkey.root = root;
    ev.xkey.x = 5;
    ev.xkey.y = 6;
    ev.xkey.state = state;
    ev.xkey.keycode = XKeysymToKeycode(dpy, sym);
    ev.xkey.same_screen = True;
    send(&ev, press ? KeyPressMask : KeyReleaseMask);
}

static void button(int b, int press, int x, int y)
{
    XEvent ev = {0};
    ev.type = press ? ButtonPress : ButtonRelease;
    ev.xbutton.root = root;
    ev.xbutton.button = b;
    ev.xbutton.x = x;
    ev.xbutton.y = y;
    ev.xbutton.x_root = x;
    ev.xbutton.y_root = y;
    ev.xbutton.same_screen = True;
    send(&ev, press ? ButtonPressMask : ButtonReleaseMask);
}

static void motion(int x, int y, unsigned int state)
{
    XEvent ev = {0};
    ev.type = MotionNotify;
    ev.xmotion.root = root;
    ev.xmotion.x = x;
    ev.xmotion.y = y;
    ev.xmotion.x_root = x;
    ev.xmotion.y_root = y;
    ev.xmotion.state = state;
    ev.xmotion.same_screen = True;
    send(&ev, PointerMotionMask);
}

int main(int argc, char **argv)
{
    dpy = XOpenDisplay(NULL);
    if (!dpy || argc < 2)
        return 2;
    root = DefaultRootWindow(dpy);
    for (int i = 0; i < 200 && !(win = find(root, argv[1])); i++)
        usleep(20000);
    if (!win) {
        fprintf(stderr, "send_events: no window named %s\n", argv[1]);
        return 1;
    }
    key(XK_a, 1, ShiftMask);
    key(XK_a, 0, 0);
    key(XK_F1, 1, 0);
    button(1, 1, 10, 11);
    motion(12, 13, Button1Mask);
    button(1, 0, 12, 13);
    motion(14, 15, 0);
    XEvent ev = {0};
    ev.type = EnterNotify;
    ev.xcrossing.root = root;
    send(&ev, EnterWindowMask);
    button(3, 1, 20, 20);
    button(3, 0, 25, 23);
    XResizeWindow(dpy, win, 100, 70);
    XFlush(dpy);
    usleep(200000);
    key(XK_q, 1, 0);
    XCloseDisplay(dpy);
    return 0;
}
