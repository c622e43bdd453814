# hydrorotor — one plain Makefile (STYLE B1–B3). Sources are found by wildcard, so a new
# file in core/, api/ (and its folders, two deep), server/ or tests/<layer>/ needs no edit here.

CC      ?= cc
CSTD     = -std=c11
WARN     = -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
           -Wwrite-strings -Wformat=2 -Wvla
CFLAGS_RELEASE = $(CSTD) $(WARN) -O2 -g -DNDEBUG
CFLAGS_ASAN    = $(CSTD) $(WARN) -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined \
                 -fno-sanitize-recover=all -DCORE_FAULT_INJECTION
CFLAGS_TSAN    = $(CSTD) $(WARN) -O1 -g -fsanitize=thread
SRV_CPPFLAGS   = -D_POSIX_C_SOURCE=200809L -I/usr/include/postgresql
CPPFLAGS       = -I.
LDLIBS         = -lsodium -lmicrohttpd -lcjson -lsqlite3 -lpq -lfftw3 -llapacke -llapack -lblas -ludunits2 -lm -pthread

# B: build directory (helpers working side by side use their own, e.g. make B=build-eig).
# TESTS: restrict the runner to these test sources; TEST_LIBS: layers the runner links.
B         ?= build
TEST_LIBS ?= srv api core

CORE_SRC   := $(sort $(wildcard core/*.c))
API_SRC    := $(sort $(wildcard api/*.c api/*/*.c api/*/*/*.c))
SRV_SRC    := $(sort $(wildcard server/*.c))
SRV_LIBSRC := $(filter-out server/main.c,$(SRV_SRC))
ALL_TESTS  := $(sort $(wildcard tests/core/test_*.c tests/api/test_*.c tests/server/test_*.c))
TEST_SRC   := $(if $(TESTS),$(TESTS),$(ALL_TESTS))
TEST_DIRS  := $(sort $(dir $(TEST_SRC)))
TEST_HELP  := $(sort $(filter-out $(ALL_TESTS),$(wildcard $(addsuffix *.c,$(TEST_DIRS)))))
BENCH_SRC  := $(sort $(wildcard bench/*.c))
ALL_C_H    := $(sort $(wildcard core/*.[ch] api/*.[ch] api/*/*.[ch] api/*/*/*.[ch] server/*.[ch] tests/*.[ch] tests/*/*.[ch] bench/*.[ch]))

# $(call objs,VARIANT,SOURCES)
objs = $(patsubst %.c,$(B)/$(1)/%.o,$(2))

# The default goal is the first rule: `make` with no target installs what is missing
# (scripts/bootstrap.sh) and builds build/hydrorotor.
all:
	@sh scripts/bootstrap.sh build
	@$(MAKE) --no-print-directory $(B)/hydrorotor

FORCE:
.PHONY: FORCE all release asan tsan test tsan-test bench run format format-check check-layers \
        check-globals clean bootstrap ci openapi check-openapi example-tables \
        check-example-tables check-example-results fuzz

bootstrap:
	@sh scripts/bootstrap.sh build

# ---- per-variant rules ---------------------------------------------------------------
define variant
$(B)/$(1)/core/%.o: core/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(CFLAGS_$(2)) $$(CPPFLAGS) -MMD -MP -c $$< -o $$@
$(B)/$(1)/api/%.o: api/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(CFLAGS_$(2)) $$(CPPFLAGS) -MMD -MP -c $$< -o $$@
$(B)/$(1)/server/%.o: server/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(CFLAGS_$(2)) $$(CPPFLAGS) $$(SRV_CPPFLAGS) -MMD -MP -c $$< -o $$@
$(B)/$(1)/tests/%.o: tests/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(CFLAGS_$(2)) $$(CPPFLAGS) $$(SRV_CPPFLAGS) -MMD -MP -c $$< -o $$@
$(B)/$(1)/bench/%.o: bench/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(CFLAGS_$(2)) $$(CPPFLAGS) $$(SRV_CPPFLAGS) -MMD -MP -c $$< -o $$@
$(B)/$(1)/libcore.a: $(call objs,$(1),$(CORE_SRC))
	@rm -f $$@
	ar rcs $$@ $$^
$(B)/$(1)/libapi.a: $(call objs,$(1),$(API_SRC))
	@rm -f $$@
	ar rcs $$@ $$^
$(B)/$(1)/libsrv.a: $(call objs,$(1),$(SRV_LIBSRC))
	@rm -f $$@
	ar rcs $$@ $$^
$(B)/$(1)/hydrorotor: $(B)/$(1)/server/main.o $(B)/$(1)/libsrv.a $(B)/$(1)/libapi.a $(B)/$(1)/libcore.a
	$$(CC) $$(CFLAGS_$(2)) -o $$@ $$^ $$(LDLIBS)
$(B)/$(1)/tests/table.c: $(TEST_SRC) tests/gen_table.sh FORCE
	@mkdir -p $$(@D)
	@sh tests/gen_table.sh $(TEST_SRC) > $$@.tmp
	@if cmp -s $$@.tmp $$@; then rm -f $$@.tmp; else mv $$@.tmp $$@; fi
$(B)/$(1)/tests/table.o: $(B)/$(1)/tests/table.c
	$$(CC) $$(CFLAGS_$(2)) -c $$< -o $$@
$(B)/$(1)/tests/run: $(B)/$(1)/tests/run.o $(B)/$(1)/tests/table.o $(call objs,$(1),$(TEST_SRC) $(TEST_HELP)) $(patsubst %,$(B)/$(1)/lib%.a,$(TEST_LIBS))
	$$(CC) $$(CFLAGS_$(2)) -o $$@ $$^ $$(LDLIBS)
-include $(shell find $(B)/$(1) -name '*.d' 2>/dev/null)
endef
$(eval $(call variant,release,RELEASE))
$(eval $(call variant,asan,ASAN))
$(eval $(call variant,tsan,TSAN))

$(B)/hydrorotor: $(B)/release/hydrorotor
	cp $< $@

# `hydrorotor --version` names the tree it was built from: `git describe` baked into
# server/version.o only (GIT_DESCRIBE=... overrides, e.g. in a container build without .git;
# "unknown" outside a checkout). The stamp file changes only when the description does, so
# a new commit recompiles one file.
ifeq ($(origin GIT_DESCRIBE),undefined)
GIT_DESCRIBE := $(shell git describe --always --dirty 2>/dev/null || echo unknown)
endif
$(B)/git-describe: FORCE
	@mkdir -p $(@D)
	@echo '$(GIT_DESCRIBE)' > $@.tmp
	@if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi
$(foreach v,release asan tsan,$(B)/$(v)/server/version.o): $(B)/git-describe
$(foreach v,release asan tsan,$(B)/$(v)/server/version.o): CPPFLAGS += -DHYDROROTOR_GIT='"$(GIT_DESCRIBE)"'

# -larpack: bench/bench_eig.c's comparison with ARPACK-NG only (core/ does not use it)
$(B)/release/bench/run: $(call objs,release,$(BENCH_SRC)) $(B)/release/libsrv.a $(B)/release/libapi.a $(B)/release/libcore.a
	$(CC) $(CFLAGS_RELEASE) -o $@ $^ $(LDLIBS) -larpack

# ---- fuzzing: clang's libFuzzer over the JSON and CSV parsers (tests/fuzz/fuzz_*.c), each
# for FUZZ_SECONDS from the seeds in tests/fuzz/corpus/<name>; new inputs go to
# $(B)/fuzz/corpus-<name>, findings to $(B)/fuzz/ (crash-*, leak-*) and fail the target.
CFLAGS_FUZZ   = $(CSTD) $(filter-out -Werror,$(WARN)) -O1 -g -fno-omit-frame-pointer \
                -fsanitize=fuzzer-no-link,address,undefined
FUZZ_SECONDS ?= 60
FUZZERS      := $(patsubst tests/fuzz/%.c,%,$(wildcard tests/fuzz/fuzz_*.c))
$(eval $(call variant,fuzz,FUZZ))
$(B)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c $(B)/fuzz/libapi.a $(B)/fuzz/libcore.a
	$(CC) $(CFLAGS_FUZZ) -fsanitize=fuzzer $(CPPFLAGS) -o $@ $^ $(LDLIBS)

# ---- user targets ---------------------------------------------------------------------
release: $(B)/hydrorotor
asan: $(B)/asan/hydrorotor $(B)/asan/tests/run
tsan: $(B)/tsan/hydrorotor $(B)/tsan/tests/run
	OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 TSAN_OPTIONS=halt_on_error=1 \
	HYDROROTOR_BIN=$(B)/tsan/hydrorotor $(B)/tsan/tests/run tsan

test:
	@sh scripts/bootstrap.sh test
	@$(MAKE) --no-print-directory asan $(B)/hydrorotor
	@B=$(B) sh scripts/run_tests.sh $(T)

bench:
	@sh scripts/bootstrap.sh bench
	@$(MAKE) --no-print-directory $(B)/hydrorotor $(B)/release/bench/run
	@sh scripts/bench.sh

fuzz: CC = clang
fuzz: $(addprefix $(B)/fuzz/,$(FUZZERS))
	@# libFuzzer's progress goes to $(B)/fuzz/NAME.log; its final stats, or the log's tail
	@# with the crash, to the terminal
	@for f in $(FUZZERS); do mkdir -p $(B)/fuzz/corpus-$$f && \
	    if (cd $(B)/fuzz && OPENBLAS_NUM_THREADS=1 ./$$f -max_len=65536 -timeout=10 \
	        -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 corpus-$$f \
	        $(CURDIR)/tests/fuzz/corpus/$$f >$$f.log 2>&1); then \
	        echo "fuzz $$f: $$(grep -E '^stat::number_of_executed_units' $(B)/fuzz/$$f.log | \
	            sed 's/.*: *//') runs, no crash (log $(B)/fuzz/$$f.log)"; \
	    else tail -n 40 $(B)/fuzz/$$f.log; echo "fuzz $$f: FAILED"; exit 1; fi; done

run:
	@sh scripts/bootstrap.sh build
	@$(MAKE) --no-print-directory $(B)/hydrorotor
	@mkdir -p var
	OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 ./$(B)/hydrorotor serve --db var/hydrorotor.db \
	    --listen 127.0.0.1:8080 --examples examples

format:
	clang-format -i $(ALL_C_H)

format-check:
	clang-format --dry-run -Werror $(ALL_C_H)

check-layers:
	@sh scripts/check_layers.sh

.PHONY: check-sizes
check-sizes: # api/: files <= 800 lines, functions over 120 lines say why (api/README.md)
	@sh scripts/check_sizes.sh

# Every example request's result JSON and plots, to the byte, against tests/golden/ (issue 13).
check-example-results: $(B)/hydrorotor
	@sh scripts/check_example_results.sh $(B)/hydrorotor

openapi:
	@sh scripts/openapi.sh

check-openapi:
	@sh scripts/openapi.sh --check

# @redocly/cli (pinned in tests/openapi/package.json) must report 0 errors and 0 warnings.
.PHONY: lint-openapi
lint-openapi:
	@sh scripts/openapi-lint.sh

# What .ci/run also checks (issue 15): citations resolve inside the repository; docker/'s
# runtime libraries cover what the binary links; README.md's tour runs as written.
.PHONY: check-docs check-docker readme-tour
check-docs:
	@sh scripts/check_docs.sh
check-docker: $(B)/hydrorotor
	@sh scripts/check_docker.sh $(B)/hydrorotor
readme-tour: $(B)/hydrorotor
	@sh scripts/readme_tour.sh

# examples/README.md and docs/rim_offset.md tables, computed by running the examples
example-tables: $(B)/hydrorotor
	HYDROROTOR=$(B)/hydrorotor python3 scripts/example_tables.py

check-example-tables: $(B)/hydrorotor
	@HYDROROTOR=$(B)/hydrorotor python3 scripts/example_tables.py --check

check-globals: $(B)/release/libcore.a $(B)/release/libapi.a
	@sh scripts/check_globals.sh $(B)/release/libcore.a $(B)/release/libapi.a

clean:
	rm -rf $(B)
