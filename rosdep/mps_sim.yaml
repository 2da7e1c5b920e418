# rosdep keys that mps_sim's package.xml uses and rosdistro does not define. Add this file to
# rosdep's sources (docs/architecture.md, Packaging):
#   echo "yaml file://$PWD/rosdep/mps_sim.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/50-mps-sim.list
libhypre-dev:
  debian: [libhypre-dev]
  ubuntu: [libhypre-dev]
libnifti2-dev:
  debian: [libnifti2-dev]
  ubuntu: [libnifti2-dev]
libopenmpi-dev:
  debian: [libopenmpi-dev]
  ubuntu: [libopenmpi-dev]
