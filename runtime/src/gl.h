// OpenGL declarations for the runtime: core profile prototypes, resolved by linking libOpenGL
// (GLVND), which dispatches to whichever context is current (EGL, GLX or a GLFW window).
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
