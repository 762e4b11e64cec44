# A task type naming a module that is not installed: refused at load, with how to make it importable.
name: task_module_missing
robot: {type: urdf, example_robot_data: ur5}
initial: {posture: neutral}
controller:
  law: qp
  tasks:
    - {type: "no_such_package_of_mine.tasks:HeightTask", frame: tool0, height: 0.3}
