/* check_windows_macros.c - the implementation compiled with the macros that <windows.h>
   defines over ordinary words: near and far (minwindef.h, empty), small (rpcndr.h, char), and
   min and max (function-like). Engines and tools on Windows include windows.h before a
   single-header library, so the header must not use these words as identifiers. The
   Makefile's check-compile builds this as C99 and as C++17. */
#define near
#define far
#define small char
#define min(a, b) (((a) < (b)) ? (a) : (b))
#define max(a, b) (((a) > (b)) ? (a) : (b))
#define RAVAC_IMPLEMENTATION
#include "ravac.h"
#ifdef __cplusplus
#include "ravac.hpp" /* the C++ layer as well, compiled as C++ */
#endif
