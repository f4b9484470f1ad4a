// Why src/core/gl/OSMesaContext.cpp makes its contexts with LeakSanitizer
// looking away: this program only creates, binds and destroys OSMesa
// contexts, as OSMesaContext.cpp does, and LeakSanitizer reports 480 bytes
// for one context (Mesa 22.3, Debian 12), 160 to 230 more for each further
// one. Check again after a Mesa upgrade:
//   gcc -fsanitize=address tests/sanitize/osmesa-leak.c $(pkg-config --cflags --libs osmesa) -o /tmp/osmesa-leak
//   /tmp/osmesa-leak 1    # exits 1 with "SUMMARY: ... 480 byte(s) leaked" while Mesa leaks
#include <GL/osmesa.h>
#include <stdlib.h>

int main(int argc, char** argv) {
  const int contexts = argc > 1 ? atoi(argv[1]) : 1;
  static unsigned char buffer[4 * 4 * 4];
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                            OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  for (int i = 0; i < contexts; ++i) {
    OSMesaContext context = OSMesaCreateContextAttribs(attributes, NULL);
    if (!context || !OSMesaMakeCurrent(context, buffer, GL_UNSIGNED_BYTE, 4, 4)) return 2;
    OSMesaDestroyContext(context);
  }
  return 0;
}
