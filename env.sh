# Source this file from bash to use the project by hand:   source env.sh
# It puts the project's venv (.venv) first on PATH and sources the catkin workspace that
# `make setup` builds in build/, so roslaunch, rostest and rosrun find hri_assembly_task.
#
# ROS 1 has no authentication: anyone who reaches the master can command the robot. Unless you
# have set ROS_MASTER_URI, ROS_HOSTNAME or ROS_IP yourself, everything stays on the loopback
# interface. To spread the nodes over machines, set them before sourcing (README, "Several machines").
_hri_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
if [ ! -x "$_hri_root/.venv/bin/python" ] || [ ! -f "$_hri_root/build/devel/setup.bash" ]; then
  echo "env.sh: the environment is not built yet; run 'make setup' in $_hri_root" >&2
  return 1 2>/dev/null || exit 1
fi
# shellcheck disable=SC1091
source "$_hri_root/build/devel/setup.bash"
export VIRTUAL_ENV="$_hri_root/.venv"
case ":$PATH:" in
  *":$VIRTUAL_ENV/bin:"*) ;;
  *) export PATH="$VIRTUAL_ENV/bin:$PATH" ;;
esac
if [ -z "${ROS_MASTER_URI:-}" ]; then
  export ROS_MASTER_URI="http://127.0.0.1:11311"
fi
if [ -z "${ROS_HOSTNAME:-}" ] && [ -z "${ROS_IP:-}" ]; then
  export ROS_IP="127.0.0.1"
fi
export HRI_ASSEMBLY_TASK_ROOT="$_hri_root"
unset _hri_root
