// LD_PRELOAD shim for tests/cli/probe_fields.sh: SIGKILLs the process at its VB_KILL_AT_RENAME-th call of
// rename(2), renameat(2) or renameat2(2), before that rename happens (a crash at exactly that point: every
// earlier rename done, that one and every later one not). Without the variable it only counts; with
// VB_RENAME_LOG=FILE it appends "N from to" per call, so a test can see how many renames a command makes.
// VB_NO_RENAME_EXCHANGE=1 makes renameat2(RENAME_EXCHANGE) fail with EINVAL, as on a file system without it.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

static int calls;

static void at_rename(const char* from, const char* to) {
  const int n = __atomic_add_fetch(&calls, 1, __ATOMIC_SEQ_CST);
  const char* log = getenv("VB_RENAME_LOG");
  if (log && *log) {
    FILE* f = fopen(log, "a");
    if (f) {
      fprintf(f, "%d %s %s\n", n, from, to);
      fclose(f);
    }
  }
  const char* at = getenv("VB_KILL_AT_RENAME");
  if (at && atoi(at) == n) {
    fprintf(stderr, "kill_at_rename: SIGKILL at rename %d (%s -> %s)\n", n, from, to);
    kill(getpid(), SIGKILL);
  }
}

int rename(const char* from, const char* to) {
  static int (*real)(const char*, const char*);
  if (!real) real = (int (*)(const char*, const char*))dlsym(RTLD_NEXT, "rename");
  at_rename(from, to);
  return real(from, to);
}

int renameat(int fd1, const char* from, int fd2, const char* to) {
  static int (*real)(int, const char*, int, const char*);
  if (!real) real = (int (*)(int, const char*, int, const char*))dlsym(RTLD_NEXT, "renameat");
  at_rename(from, to);
  return real(fd1, from, fd2, to);
}

int renameat2(int fd1, const char* from, int fd2, const char* to, unsigned int flags) {
  static int (*real)(int, const char*, int, const char*, unsigned int);
  if (!real) real = (int (*)(int, const char*, int, const char*, unsigned int))dlsym(RTLD_NEXT, "renameat2");
  at_rename(from, to);
  const char* no_exchange = getenv("VB_NO_RENAME_EXCHANGE");
  if ((flags & RENAME_EXCHANGE) && no_exchange && *no_exchange == '1') {
    errno = EINVAL;
    return -1;
  }
  return real(fd1, from, fd2, to, flags);
}
