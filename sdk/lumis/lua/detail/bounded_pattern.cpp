// Lua 5.4.4's pattern matcher (lstrlib.c, "PATTERN MATCHING"; Copyright (C) 1994-2022 Lua.org,
// PUC-Rio, MIT licence) ported to C++ with one change: every step is charged to the sandbox's
// budget (step()). Lua errors here longjmp: no frame holds a C++ object with a destructor.
#include <lumis/lua/detail/bounded_pattern.hpp>
#include <lumis/lua/detail/sandbox_state.hpp>

#include <cctype>
#include <cstddef>
#include <cstring>

namespace lumis::lua_detail {
namespace {

constexpr int kMaxCaptures = 32;    // LUA_MAXCAPTURES
constexpr int kMaxMatchDepth = 200; // MAXCCALLS of lstrlib.c
constexpr std::ptrdiff_t kCaptureUnfinished = -1;
constexpr std::ptrdiff_t kCapturePosition = -2;
constexpr char kEscape = '%';
constexpr const char* kSpecials = "^$*+?.([%-";

int uchar(char c) { return static_cast<unsigned char>(c); }

struct MatchState {
    const char* src_init;
    const char* src_end;
    const char* p_end;
    lua_State* L;
    SandboxState* sandbox;
    int matchdepth;
    int level;
    struct {
        const char* init;
        std::ptrdiff_t len;
    } capture[kMaxCaptures];
};

// One unit of the budget per step; past it the callback trips (and raises) like the hook does.
void step(MatchState* ms)
{
    SandboxState& sandbox = *ms->sandbox;
    if (++sandbox.instructions_used > sandbox.instruction_limit || sandbox.tripped != TripReason::None)
        charge(ms->L, 0);
}

const char* match(MatchState* ms, const char* s, const char* p);

int checkCapture(MatchState* ms, int l)
{
    l -= '1';
    if (l < 0 || l >= ms->level || ms->capture[l].len == kCaptureUnfinished)
        return luaL_error(ms->L, "invalid capture index %%%d", l + 1);
    return l;
}

int captureToClose(MatchState* ms)
{
    int level = ms->level;
    for (level--; level >= 0; level--)
        if (ms->capture[level].len == kCaptureUnfinished)
            return level;
    return luaL_error(ms->L, "invalid pattern capture");
}

const char* classEnd(MatchState* ms, const char* p)
{
    switch (*p++) {
    case kEscape:
        if (p == ms->p_end)
            luaL_error(ms->L, "malformed pattern (ends with '%%')");
        return p + 1;
    case '[':
        if (*p == '^')
            p++;
        do { // look for a ']'
            if (p == ms->p_end)
                luaL_error(ms->L, "malformed pattern (missing ']')");
            if (*(p++) == kEscape && p < ms->p_end)
                p++; // skip escapes (e.g. '%]')
        } while (*p != ']');
        return p + 1;
    default: return p;
    }
}

bool matchClass(int c, int cl)
{
    bool res;
    switch (std::tolower(cl)) {
    case 'a': res = std::isalpha(c) != 0; break;
    case 'c': res = std::iscntrl(c) != 0; break;
    case 'd': res = std::isdigit(c) != 0; break;
    case 'g': res = std::isgraph(c) != 0; break;
    case 'l': res = std::islower(c) != 0; break;
    case 'p': res = std::ispunct(c) != 0; break;
    case 's': res = std::isspace(c) != 0; break;
    case 'u': res = std::isupper(c) != 0; break;
    case 'w': res = std::isalnum(c) != 0; break;
    case 'x': res = std::isxdigit(c) != 0; break;
    case 'z': res = (c == 0); break; // deprecated option
    default: return cl == c;
    }
    return std::islower(cl) != 0 ? res : !res;
}

bool matchBracketClass(int c, const char* p, const char* ec)
{
    bool sig = true;
    if (*(p + 1) == '^') {
        sig = false;
        p++; // skip the '^'
    }
    while (++p < ec) {
        if (*p == kEscape) {
            p++;
            if (matchClass(c, uchar(*p)))
                return sig;
        } else if (*(p + 1) == '-' && p + 2 < ec) {
            p += 2;
            if (uchar(*(p - 2)) <= c && c <= uchar(*p))
                return sig;
        } else if (uchar(*p) == c) {
            return sig;
        }
    }
    return !sig;
}

bool singleMatch(MatchState* ms, const char* s, const char* p, const char* ep)
{
    if (s >= ms->src_end)
        return false;
    const int c = uchar(*s);
    switch (*p) {
    case '.': return true; // matches any char
    case kEscape: return matchClass(c, uchar(*(p + 1)));
    case '[': return matchBracketClass(c, p, ep - 1);
    default: return uchar(*p) == c;
    }
}

const char* matchBalance(MatchState* ms, const char* s, const char* p)
{
    if (p >= ms->p_end - 1)
        luaL_error(ms->L, "malformed pattern (missing arguments to '%%b')");
    if (s >= ms->src_end || *s != *p)
        return nullptr;
    const char b = *p;
    const char e = *(p + 1);
    int cont = 1;
    while (++s < ms->src_end) {
        step(ms);
        if (*s == e) {
            if (--cont == 0)
                return s + 1;
        } else if (*s == b) {
            cont++;
        }
    }
    return nullptr; // string ends out of balance
}

const char* maxExpand(MatchState* ms, const char* s, const char* p, const char* ep)
{
    std::ptrdiff_t i = 0; // counts maximum expand for item
    while (singleMatch(ms, s + i, p, ep)) {
        step(ms);
        i++;
    }
    // keeps trying to match with the maximum repetitions
    while (i >= 0) {
        const char* res = match(ms, s + i, ep + 1);
        if (res != nullptr)
            return res;
        i--; // else didn't match; reduce 1 repetition to try again
    }
    return nullptr;
}

const char* minExpand(MatchState* ms, const char* s, const char* p, const char* ep)
{
    for (;;) {
        const char* res = match(ms, s, ep + 1);
        if (res != nullptr)
            return res;
        if (!singleMatch(ms, s, p, ep))
            return nullptr;
        s++; // try with one more repetition
    }
}

const char* startCapture(MatchState* ms, const char* s, const char* p, std::ptrdiff_t what)
{
    const int level = ms->level;
    if (level >= kMaxCaptures)
        luaL_error(ms->L, "too many captures");
    ms->capture[level].init = s;
    ms->capture[level].len = what;
    ms->level = level + 1;
    const char* res = match(ms, s, p);
    if (res == nullptr)
        ms->level--; // undo capture
    return res;
}

const char* endCapture(MatchState* ms, const char* s, const char* p)
{
    const int l = captureToClose(ms);
    ms->capture[l].len = s - ms->capture[l].init; // close capture
    const char* res = match(ms, s, p);
    if (res == nullptr)
        ms->capture[l].len = kCaptureUnfinished; // undo capture
    return res;
}

const char* matchCapture(MatchState* ms, const char* s, int l)
{
    l = checkCapture(ms, l);
    const auto len = static_cast<std::size_t>(ms->capture[l].len);
    charge(ms->L, len / 64);
    if (static_cast<std::size_t>(ms->src_end - s) >= len && std::memcmp(ms->capture[l].init, s, len) == 0)
        return s + len;
    return nullptr;
}

const char* match(MatchState* ms, const char* s, const char* p)
{
    step(ms);
    if (ms->matchdepth-- == 0)
        luaL_error(ms->L, "pattern too complex");
init: // using goto's to optimize tail recursion
    if (p != ms->p_end) {
        switch (*p) {
        case '(':                // start capture
            if (*(p + 1) == ')') // position capture?
                s = startCapture(ms, s, p + 2, kCapturePosition);
            else
                s = startCapture(ms, s, p + 1, kCaptureUnfinished);
            break;
        case ')': // end capture
            s = endCapture(ms, s, p + 1);
            break;
        case '$':
            if (p + 1 != ms->p_end) // is the '$' the last char in pattern?
                goto dflt;
            s = (s == ms->src_end) ? s : nullptr; // check end of string
            break;
        case kEscape: // escaped sequences not in the format class[*+?-]?
            switch (*(p + 1)) {
            case 'b': // balanced string?
                s = matchBalance(ms, s, p + 2);
                if (s != nullptr) {
                    p += 4;
                    step(ms);
                    goto init;
                }
                break;
            case 'f': { // frontier?
                p += 2;
                if (*p != '[')
                    luaL_error(ms->L, "missing '[' after '%%f' in pattern");
                const char* ep = classEnd(ms, p);
                const char previous = (s == ms->src_init) ? '\0' : *(s - 1);
                const char current = (s < ms->src_end) ? *s : '\0';
                if (!matchBracketClass(uchar(previous), p, ep - 1) && matchBracketClass(uchar(current), p, ep - 1)) {
                    p = ep;
                    step(ms);
                    goto init;
                }
                s = nullptr; // match failed
                break;
            }
            case '0':
            case '1':
            case '2':
            case '3':
            case '4':
            case '5':
            case '6':
            case '7':
            case '8':
            case '9': // capture results (%0-%9)?
                s = matchCapture(ms, s, uchar(*(p + 1)));
                if (s != nullptr) {
                    p += 2;
                    step(ms);
                    goto init;
                }
                break;
            default: goto dflt;
            }
            break;
        default:
        dflt : {                                              // pattern class plus optional suffix
            const char* ep = classEnd(ms, p);                 // points to optional suffix
            if (!singleMatch(ms, s, p, ep)) {                 // does not match at least once?
                if (*ep == '*' || *ep == '?' || *ep == '-') { // accept empty?
                    p = ep + 1;
                    step(ms);
                    goto init;
                }
                s = nullptr; // '+' or no suffix: fail
            } else {         // matched once
                switch (*ep) {
                case '?': { // optional
                    const char* res = match(ms, s + 1, ep + 1);
                    if (res != nullptr) {
                        s = res;
                    } else {
                        p = ep + 1;
                        step(ms);
                        goto init;
                    }
                    break;
                }
                case '+': // 1 or more repetitions
                    s = maxExpand(ms, s + 1, p, ep);
                    break;
                case '*': // 0 or more repetitions
                    s = maxExpand(ms, s, p, ep);
                    break;
                case '-': // 0 or more repetitions (minimum)
                    s = minExpand(ms, s, p, ep);
                    break;
                default: // no suffix
                    s++;
                    p = ep;
                    step(ms);
                    goto init;
                }
            }
            break;
        }
        }
    }
    ms->matchdepth++;
    return s;
}

const char* memFind(lua_State* L, const char* s1, std::size_t l1, const char* s2, std::size_t l2)
{
    charge(L, 1 + l1 / 64);
    if (l2 == 0)
        return s1; // empty strings are everywhere
    if (l2 > l1)
        return nullptr;
    l2--;         // 1st char will be checked by 'memchr'
    l1 = l1 - l2; // 's2' cannot be found after that
    const char* init;
    while (l1 > 0 && (init = static_cast<const char*>(std::memchr(s1, *s2, l1))) != nullptr) {
        init++; // 1st char is already checked
        if (std::memcmp(init, s2 + 1, l2) == 0)
            return init - 1;
        l1 -= static_cast<std::size_t>(init - s1); // correct 'l1' and 's1' to try again
        s1 = init;
    }
    return nullptr;
}

std::ptrdiff_t getOneCapture(MatchState* ms, int i, const char* s, const char* e, const char** cap)
{
    if (i >= ms->level) {
        if (i != 0)
            luaL_error(ms->L, "invalid capture index %%%d", i + 1);
        *cap = s;
        return e - s;
    }
    const std::ptrdiff_t capl = ms->capture[i].len;
    *cap = ms->capture[i].init;
    if (capl == kCaptureUnfinished)
        luaL_error(ms->L, "unfinished capture");
    else if (capl == kCapturePosition)
        lua_pushinteger(ms->L, (ms->capture[i].init - ms->src_init) + 1);
    return capl;
}

void pushOneCapture(MatchState* ms, int i, const char* s, const char* e)
{
    const char* cap;
    const std::ptrdiff_t l = getOneCapture(ms, i, s, e, &cap);
    if (l != kCapturePosition)
        lua_pushlstring(ms->L, cap, static_cast<std::size_t>(l));
}

int pushCaptures(MatchState* ms, const char* s, const char* e)
{
    const int nlevels = (ms->level == 0 && s != nullptr) ? 1 : ms->level;
    luaL_checkstack(ms->L, nlevels, "too many captures");
    for (int i = 0; i < nlevels; i++)
        pushOneCapture(ms, i, s, e);
    return nlevels;
}

bool noSpecials(const char* p, std::size_t l)
{
    std::size_t upto = 0;
    do {
        if (std::strpbrk(p + upto, kSpecials) != nullptr)
            return false;
        upto += std::strlen(p + upto) + 1; // may have more after \0
    } while (upto <= l);
    return true;
}

void prepareState(MatchState* ms, lua_State* L, const char* s, std::size_t ls, const char* p, std::size_t lp)
{
    ms->L = L;
    ms->sandbox = &sandboxOf(L);
    ms->matchdepth = kMaxMatchDepth;
    ms->src_init = s;
    ms->src_end = s + ls;
    ms->p_end = p + lp;
}

void restartState(MatchState* ms) { ms->level = 0; }

std::size_t relativeStart(lua_Integer pos, std::size_t len)
{
    if (pos > 0)
        return static_cast<std::size_t>(pos);
    if (pos == 0)
        return 1;
    if (pos < -static_cast<lua_Integer>(len))
        return 1; // clip to 1
    return len + static_cast<std::size_t>(pos) + 1;
}

int findAux(lua_State* L, bool find)
{
    std::size_t ls, lp;
    const char* s = luaL_checklstring(L, 1, &ls);
    const char* p = luaL_checklstring(L, 2, &lp);
    const std::size_t init = relativeStart(luaL_optinteger(L, 3, 1), ls) - 1;
    if (init > ls) { // start after string's end?
        luaL_pushfail(L);
        return 1;
    }
    if (find && (lua_toboolean(L, 4) != 0 || noSpecials(p, lp))) { // a plain search
        const char* s2 = memFind(L, s + init, ls - init, p, lp);
        if (s2 != nullptr) {
            lua_pushinteger(L, (s2 - s) + 1);
            lua_pushinteger(L, static_cast<lua_Integer>(static_cast<std::size_t>(s2 - s) + lp));
            return 2;
        }
    } else {
        MatchState ms;
        const char* s1 = s + init;
        const bool anchor = (*p == '^');
        if (anchor) {
            p++;
            lp--; // skip anchor character
        }
        prepareState(&ms, L, s, ls, p, lp);
        do {
            restartState(&ms);
            const char* res = match(&ms, s1, p);
            if (res != nullptr) {
                if (find) {
                    lua_pushinteger(L, (s1 - s) + 1); // start
                    lua_pushinteger(L, res - s);      // end
                    return pushCaptures(&ms, nullptr, nullptr) + 2;
                }
                return pushCaptures(&ms, s1, res);
            }
        } while (s1++ < ms.src_end && !anchor);
    }
    luaL_pushfail(L); // not found
    return 1;
}

struct GMatchState {
    const char* src;       // current position
    const char* p;         // pattern
    const char* lastmatch; // end of last match
    MatchState ms;
};

int gmatchStep(lua_State* L)
{
    auto* gm = static_cast<GMatchState*>(lua_touserdata(L, lua_upvalueindex(3)));
    gm->ms.L = L;
    gm->ms.sandbox = &sandboxOf(L);
    for (const char* src = gm->src; src <= gm->ms.src_end; src++) {
        restartState(&gm->ms);
        const char* e = match(&gm->ms, src, gm->p);
        if (e != nullptr && e != gm->lastmatch) {
            gm->src = gm->lastmatch = e;
            return pushCaptures(&gm->ms, src, e);
        }
    }
    return 0; // not found
}

void addReplacementString(MatchState* ms, luaL_Buffer* b, const char* s, const char* e)
{
    std::size_t l;
    lua_State* L = ms->L;
    const char* news = lua_tolstring(L, 3, &l);
    const char* p;
    while ((p = static_cast<const char*>(std::memchr(news, kEscape, l))) != nullptr) {
        luaL_addlstring(b, news, static_cast<std::size_t>(p - news));
        p++; // skip ESC
        if (*p == kEscape) {
            luaL_addchar(b, *p); // '%%'
        } else if (*p == '0') {
            luaL_addlstring(b, s, static_cast<std::size_t>(e - s)); // '%0'
        } else if (std::isdigit(uchar(*p)) != 0) {                  // '%n'
            const char* cap;
            const std::ptrdiff_t resl = getOneCapture(ms, *p - '1', s, e, &cap);
            if (resl == kCapturePosition)
                luaL_addvalue(b); // add position to accumulated result
            else
                luaL_addlstring(b, cap, static_cast<std::size_t>(resl));
        } else {
            luaL_error(L, "invalid use of '%c' in replacement string", kEscape);
        }
        l -= static_cast<std::size_t>(p + 1 - news);
        news = p + 1;
    }
    luaL_addlstring(b, news, l);
}

// Adds the replacement of one match; true when the subject changed.
bool addValue(MatchState* ms, luaL_Buffer* b, const char* s, const char* e, int tr)
{
    lua_State* L = ms->L;
    switch (tr) {
    case LUA_TFUNCTION: { // call the function
        lua_pushvalue(L, 3);
        const int n = pushCaptures(ms, s, e); // all captures as arguments
        lua_call(L, n, 1);
        break;
    }
    case LUA_TTABLE: // index the table
        pushOneCapture(ms, 0, s, e);
        lua_gettable(L, 3);
        break;
    default: // LUA_TNUMBER or LUA_TSTRING
        addReplacementString(ms, b, s, e);
        return true;
    }
    if (lua_toboolean(L, -1) == 0) { // nil or false?
        lua_pop(L, 1);
        luaL_addlstring(b, s, static_cast<std::size_t>(e - s)); // keep original text
        return false;
    }
    if (lua_isstring(L, -1) == 0)
        luaL_error(L, "invalid replacement value (a %s)", luaL_typename(L, -1));
    luaL_addvalue(b); // add result to accumulator
    return true;
}

} // namespace

int boundedFind(lua_State* L) { return findAux(L, true); }
int boundedMatch(lua_State* L) { return findAux(L, false); }

int boundedGmatch(lua_State* L)
{
    std::size_t ls, lp;
    const char* s = luaL_checklstring(L, 1, &ls);
    const char* p = luaL_checklstring(L, 2, &lp);
    std::size_t init = relativeStart(luaL_optinteger(L, 3, 1), ls) - 1;
    lua_settop(L, 2); // keep strings on closure to avoid being collected
    auto* gm = static_cast<GMatchState*>(lua_newuserdatauv(L, sizeof(GMatchState), 0));
    if (init > ls)     // start after string's end?
        init = ls + 1; // avoid overflows in 's + init'
    prepareState(&gm->ms, L, s, ls, p, lp);
    gm->src = s + init;
    gm->p = p;
    gm->lastmatch = nullptr;
    lua_pushcclosure(L, gmatchStep, 3);
    return 1;
}

int boundedGsub(lua_State* L)
{
    std::size_t srcl, lp;
    const char* src = luaL_checklstring(L, 1, &srcl);                                    // subject
    const char* p = luaL_checklstring(L, 2, &lp);                                        // pattern
    const char* lastmatch = nullptr;                                                     // end of last match
    const int tr = lua_type(L, 3);                                                       // replacement type
    const lua_Integer max_s = luaL_optinteger(L, 4, static_cast<lua_Integer>(srcl) + 1); // max replacements
    const bool anchor = (*p == '^');
    lua_Integer n = 0; // replacement count
    bool changed = false;
    MatchState ms;
    luaL_Buffer b;
    luaL_argexpected(L, tr == LUA_TNUMBER || tr == LUA_TSTRING || tr == LUA_TFUNCTION || tr == LUA_TTABLE, 3,
                     "string/function/table");
    luaL_buffinit(L, &b);
    if (anchor) {
        p++;
        lp--; // skip anchor character
    }
    prepareState(&ms, L, src, srcl, p, lp);
    while (n < max_s) {
        restartState(&ms);
        const char* e = match(&ms, src, p);
        if (e != nullptr && e != lastmatch) { // match?
            n++;
            changed = addValue(&ms, &b, src, e, tr) || changed;
            src = lastmatch = e;
        } else if (src < ms.src_end) { // otherwise, skip one character
            luaL_addchar(&b, *src++);
        } else {
            break; // end of subject
        }
        if (anchor)
            break;
    }
    if (!changed) {          // no changes?
        lua_pushvalue(L, 1); // return original string
    } else {
        luaL_addlstring(&b, src, static_cast<std::size_t>(ms.src_end - src));
        luaL_pushresult(&b);
    }
    lua_pushinteger(L, n);
    return 2;
}

} // namespace lumis::lua_detail
