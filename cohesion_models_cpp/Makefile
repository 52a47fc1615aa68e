# Builds the ft4cal cohesion-model plugin and the liggghts-ft4 driver against
# Debian's libliggghts-dev. Normally run by liggghts/build-plugins.sh, which
# first generates the style headers into $(BUILD)/include.
BUILD ?= ../liggghts/build
LIGGGHTS_INC ?= /usr/include/liggghts
CXX = mpicxx
# -O3 -fno-math-errno: the fused pair kernel ran the kernel deck 1.2x as fast
# as with -O2 (inline square roots, no errno branch; same values). No
# contraction into FMA and no fast-math: the forces must stay bit for bit.
CXXFLAGS ?= -O3 -fno-math-errno
CPPFLAGS = -I. -isystem $(BUILD)/include -isystem $(LIGGGHTS_INC) -DLAMMPS_GZIP
FLAGS = -std=c++11 -ffp-contract=off -fPIC -fvisibility=hidden -fvisibility-inlines-hidden -Wall -Wno-unused-variable -Wno-unused-but-set-variable -Wno-maybe-uninitialized

SRC = ft4_register_stock.cpp ft4_register_sjkr3.cpp ft4_register_sjkr_hys.cpp ft4_register_hvdw.cpp ft4_register_hsf.cpp
OBJ = $(SRC:%.cpp=$(BUILD)/obj/%.o)
HDR = $(wildcard *.h) $(wildcard $(BUILD)/include/*.h)

all: $(BUILD)/libft4cohesion.so $(BUILD)/liggghts-ft4

$(BUILD)/obj/%.o: %.cpp $(HDR) Makefile
	@mkdir -p $(BUILD)/obj
	$(CXX) $(FLAGS) $(CXXFLAGS) $(CPPFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/libft4cohesion.so: $(OBJ) plugin.map
	$(CXX) -shared -o $@ $(OBJ) -Wl,--version-script=plugin.map -Wl,--no-undefined -lliggghts

$(BUILD)/liggghts-ft4: ft4_driver.cpp $(BUILD)/libft4cohesion.so Makefile
	$(CXX) $(FLAGS) $(CXXFLAGS) $(CPPFLAGS) -o $@ ft4_driver.cpp \
	  -Wl,--no-as-needed -L$(BUILD) -lft4cohesion -Wl,--as-needed -Wl,-rpath,'$$ORIGIN' -lliggghts

# header dependencies (the installed LIGGGHTS headers included) from -MMD
-include $(OBJ:.o=.d)

.PHONY: all
