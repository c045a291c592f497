# Builds build/lib{{name}}.so, the file scene.toml loads: `make` (`make clean` removes build/).
# The flags every forcelab plugin is held to; only the FL_EXPORT descriptor symbol is exported.
{{compiler}} ?= {{default_compiler}}
FLAGS := {{std}} -O2 -fPIC -shared -fvisibility=hidden -Wall -Wextra -Werror -pedantic -Iinclude
LIB := build/lib{{name}}.so

$(LIB): {{source}} $(wildcard include/*.h include/*.hpp)
	@mkdir -p build
	$({{compiler}}) $(FLAGS) $({{flags_var}}) {{source}} -o $@ $(LDFLAGS){{libs}}

.PHONY: clean
clean:
	rm -rf build
