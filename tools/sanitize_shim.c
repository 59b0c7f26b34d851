/* LD_PRELOADed by `tools/test.sh --sanitize` only, never linked into lumis. dlclose does nothing,
 * so the Mesa/EGL driver stays mapped until the process ends: LeakSanitizer, which runs at exit,
 * can then see the driver's globals (what it still points to is not a leak) and symbolize its
 * frames, instead of reporting unloaded "<unknown module>" allocations that would otherwise
 * have to be suppressed blindly. */
int dlclose(void *handle)
{
    (void)handle;
    return 0;
}
