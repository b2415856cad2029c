#!/usr/bin/env bash
# Installs ROS 1 from Debian's packages, builds ROSPlan (and VAL's `validate`, which ROSPlan's
# snapshot carries) from ../shared/third_party, and caches both outside the clone, keyed by the
# snapshot's hash, so a second run only checks the stamp.
#
# Prints nothing on success but the path of the environment file it wrote; tests read that file
# (or PDDL_REFINE_ROS_ENV) to find the workspace. Exits 0 without building when the snapshot is
# absent, saying so: the ROS tests then skip with a notice unless PDDL_REFINE_REQUIRE_ROS is set.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
snapshot="${PDDL_REFINE_ROSPLAN_SNAPSHOT:-$root/../shared/third_party/rosplan-c8de66a.tar.gz}"
cache_root="${PDDL_REFINE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/pddl-refine}"
env_file="$cache_root/ros.env"

say() { echo "ros setup: $*" >&2; }

if [[ ! -f "$snapshot" ]]; then
    say "no ROSPlan snapshot at $snapshot; ROS tests will skip"
    exit 0
fi

# Catkin and rospy live in Debian's python, not the machine's default python3.
export PATH="/usr/bin:$PATH"

packages=(
    ros-core-dev python3-rospy libactionlib-dev libdiagnostic-msgs-dev libstd-srvs-dev libtf-dev
    libnav-msgs-dev libvisualization-msgs-dev libgeometry-msgs-dev libactionlib-msgs-dev
    ros-message-generation python3-genmsg python3-gencpp python3-genpy catkin python3-rostest
    librostest-dev freeglut3-dev coinor-libcbc-dev flex bison cmake googletest libgtest-dev
)
missing=()
for package in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" \
        || missing+=("$package")
done
if ((${#missing[@]})); then
    say "installing ${missing[*]}"
    sudo=""
    [[ $(id -u) -ne 0 ]] && sudo="sudo"
    $sudo apt-get update -qq >&2
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >&2
fi

# Bump when the build steps below change, so a cached workspace is rebuilt.
recipe=2
key="$( (cat "$snapshot"; echo "recipe $recipe") | sha256sum | cut -c1-16)"
workspace="$cache_root/rosplan-$key"
stamp="$workspace/.complete"

build_rosplan() {
    say "building ROSPlan into $workspace (about 15 minutes on 2 cores)"
    rm -rf "$workspace"
    mkdir -p "$workspace/src" "$workspace/compat"
    tar -xzf "$snapshot" -C "$workspace/src" --strip-components=1
    local deps="$workspace/src/rosplan_dependencies/CMakeLists.txt"
    # gcc 12 reports deprecated implicit copies in the RDDL parser, which -Werror makes fatal.
    sed -i 's/ -Werror / /' "$deps"
    # glibc dropped sys/vtimes.h; ROSPlan includes it but uses nothing from it.
    mkdir -p "$workspace/compat/sys"
    : >"$workspace/compat/sys/vtimes.h"
    # EsterelPlanDispatcher::printPlan is declared bool and returns nothing; gcc 12 at -O2
    # compiles the missing return into a jump into whatever follows, and the Esterel
    # dispatcher dies (SIGSEGV) on the first plan it receives, whatever the domain.
    local esterel="$workspace/src/rosplan_planning_system/src/PlanDispatch/EsterelPlanDispatcher.cpp"
    sed -i '/plan_graph_publisher.publish(msg);/a\        return true;' "$esterel"
    grep -A1 "plan_graph_publisher.publish(msg);" "$esterel" | grep -q "return true;" \
        || { say "the Esterel patch did not apply"; exit 1; }
    local flags="-DBOOST_BIND_GLOBAL_PLACEHOLDERS -include boost/bind.hpp -I$workspace/compat -w"
    (
        cd "$workspace"
        catkin_make -j2 -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release \
            -DCATKIN_ENABLE_TESTING=ON "-DCMAKE_CXX_FLAGS=$flags"
        # ROSPlan's own rostest suites for the PDDL stack (CHIMP's need its planner, not shipped).
        catkin_make -j2 PlannerInterfaceTests ProblemInterfaceTests ParsingInterfaceTests \
            PlanDispatchTests
    ) >"$workspace/build.log" 2>&1 || {
        say "catkin_make failed; the last lines of $workspace/build.log:"
        tail -40 "$workspace/build.log" >&2
        exit 1
    }
}

build_val() {
    say "building VAL's validate"
    local val_src="$workspace/src/rosplan_dependencies/VAL"
    local val_build="$workspace/val"
    rm -rf "$val_build"
    cp -r "$val_src" "$val_build"
    make -C "$val_build" -j2 validate DEPENDFLAGS="-O2 -w -Iinclude -Isrc/Parser" \
        >"$workspace/val.log" 2>&1 || {
        say "VAL failed to build; see $workspace/val.log"
        exit 1
    }
}

if [[ ! -f "$stamp" ]]; then
    start=$SECONDS
    build_rosplan
    build_val
    touch "$stamp"
    say "built in $((SECONDS - start)) s"
    # Older keys' workspaces are dead weight (a ROSPlan build is about 1 GB).
    for old in "$cache_root"/rosplan-*; do
        [[ "$old" != "$workspace" && -d "$old" ]] && rm -rf "$old"
    done
fi

mkdir -p "$cache_root"
tmp="$(mktemp "$cache_root/ros.env.XXXXXX")"
cat >"$tmp" <<EOF
PDDL_REFINE_ROSPLAN_WS=$workspace
PDDL_REFINE_VAL=$workspace/val/validate
EOF
mv "$tmp" "$env_file"
echo "$env_file"
