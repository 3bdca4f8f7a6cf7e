"""Presses a key N times in the X display $DISPLAY through the XTEST extension (libXtst, with
ctypes: no extra package), with the pointer moved to X Y first so that the window under it
gets the keys (no window manager: X's focus follows the pointer).
usage: python3 x11_keys.py X Y N [KEY] [MODIFIER]   KEY, MODIFIER: X keysym names [Up, Control_L]"""
import ctypes
import ctypes.util
import sys
import time

KEYSYMS = {"Up": 0xFF52, "Down": 0xFF54, "Home": 0xFF50, "Control_L": 0xFFE3, "Alt_L": 0xFFE9}


def main():
    x, y, n = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
    key = KEYSYMS[sys.argv[4] if len(sys.argv) > 4 else "Up"]
    mod = KEYSYMS[sys.argv[5] if len(sys.argv) > 5 else "Control_L"]
    x11 = ctypes.CDLL(ctypes.util.find_library("X11") or "libX11.so.6")
    xtst = ctypes.CDLL(ctypes.util.find_library("Xtst") or "libXtst.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XKeysymToKeycode.argtypes = [ctypes.c_void_p, ctypes.c_ulong]
    x11.XKeysymToKeycode.restype = ctypes.c_ubyte
    x11.XFlush.argtypes = [ctypes.c_void_p]
    x11.XSync.argtypes = [ctypes.c_void_p, ctypes.c_int]
    xtst.XTestFakeKeyEvent.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_ulong]
    xtst.XTestFakeMotionEvent.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_ulong]
    d = x11.XOpenDisplay(None)
    if not d:
        print("x11_keys: cannot open the X display")
        return 1
    xtst.XTestFakeMotionEvent(d, -1, x, y, 0)
    x11.XSync(d, 0)
    kc, mc = x11.XKeysymToKeycode(d, key), x11.XKeysymToKeycode(d, mod)
    for _ in range(n):
        xtst.XTestFakeKeyEvent(d, mc, 1, 0)
        xtst.XTestFakeKeyEvent(d, kc, 1, 0)
        xtst.XTestFakeKeyEvent(d, kc, 0, 0)
        xtst.XTestFakeKeyEvent(d, mc, 0, 0)
        x11.XSync(d, 0)
        time.sleep(0.05)
    return 0


if __name__ == "__main__":
    sys.exit(main())
