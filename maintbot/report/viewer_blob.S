/* The bundled replay viewer (maintbot/report/viewer, built by npm and esbuild at build time) as
   read-only data of the report library: report.html's viewer.js is written from it, so the
   binary needs no file of the source or build tree at run time. */
        .section .rodata
        .global maintbot_viewer_js
        .type maintbot_viewer_js, @object
        .balign 16
maintbot_viewer_js:
        .incbin MAINTBOT_VIEWER_JS
        .global maintbot_viewer_js_end
        .type maintbot_viewer_js_end, @object
maintbot_viewer_js_end:
        .byte 0
        .section .note.GNU-stack,"",@progbits
