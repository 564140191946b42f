/*
 * TEST SCAFFOLDING FOR WINE 8.0 ONLY: never packed into an FMU, never shipped.
 *
 * Rust's standard library (1.95) on Windows takes its random bytes from ProcessPrng in
 * bcryptprimitives.dll (Windows 10 and later have it). Wine 8.0 (Debian 12) has no
 * bcryptprimitives.dll, so every Rust executable and DLL fails to load under it
 * ("Library bcryptprimitives.dll ... not found", status c0000135). tests/wine.rs builds this
 * file with mingw-w64 into a throw-away WINEPREFIX's system32: ProcessPrng then fills the
 * buffer through advapi32's SystemFunction036 (RtlGenRandom), which Wine has.
 *
 *   x86_64-w64-mingw32-gcc -shared -O2 -o bcryptprimitives.dll bcryptprimitives.c -ladvapi32
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) {
            return FALSE;
        }
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
