/* glut_events.c: a GLUT program in a real window that prints every callback it gets, for the
 * event-loop test (send_events.c drives it). 'q' ends it. */
#include <GL/freeglut.h>
#include <stdio.h>
#include <stdlib.h>

static void say(const char *what, int a, int b, int c, int d)
{
    printf("%s %d %d %d %d\n", what, a, b, c, d);
    fflush(stdout);
}
static void display(void)
{
    glClearColor(0.0f, 0.5f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glutSwapBuffers();
    say("display", glutGet(GLUT_WINDOW_WIDTH), glutGet(GLUT_WINDOW_HEIGHT), 0, 0);
}
static void reshape(int w, int h) { say("reshape", w, h, 0, 0); glViewport(0, 0, w, h); }
static void keyboard(unsigned char key, int x, int y)
{
    say("keyboard", key, x, y, glutGetModifiers());
    if (key == 'q')
        exit(0);
}
static void keyboard_up(unsigned char key, int x, int y) { say("keyboard_up", key, x, y, 0); }
static void special(int key, int x, int y) { say("special", key, x, y, 0); }
static void mouse(int button, int state, int x, int y) { say("mouse", button, state, x, y); }
static void motion(int x, int y) { say("motion", x, y, 0, 0); }
static void passive(int x, int y) { say("passive", x, y, 0, 0); }
static void entry(int state) { say("entry", state, 0, 0, 0); }
static void visibility(int state) { say("visibility", state, 0, 0, 0); }
static void menu(int value) { say("menu", value, glutGetMenu(), 0, 0); }
static void timer(int value) { say("timer", value, glutGet(GLUT_ELAPSED_TIME) >= 40, 0, 0); }

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGB | GLUT_DOUBLE);
    glutInitWindowSize(120, 90);
    glutCreateWindow("glut_events");
    glutDisplayFunc(display);
    glutReshapeFunc(reshape);
    glutKeyboardFunc(keyboard);
    glutKeyboardUpFunc(keyboard_up);
    glutSpecialFunc(special);
    glutMouseFunc(mouse);
    glutMotionFunc(motion);
    glutPassiveMotionFunc(passive);
    glutEntryFunc(entry);
    glutVisibilityFunc(visibility);
    int m = glutCreateMenu(menu);
    glutAddMenuEntry("one", 1);
    glutAddMenuEntry("two", 2);
    glutAttachMenu(GLUT_RIGHT_BUTTON);
    say("menu_created", m, 0, 0, 0);
    glutTimerFunc(40, timer, 7);
    glutMainLoop();
    return 0;
}
