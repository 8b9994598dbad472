usage:
  mandatory-flags:
    desc: >-
      None beyond --cores: config/config.yaml is the paper-scale study. Layer other
      settings with --configfile (config/README.md explains every key); the robustness
      studies are config/robustness*.yaml.
    flags: "--cores all"
  software-stack-deployment:
    # Every rule names workflow/envs/ite.yaml, but --software-deployment-method conda
    # has never been run here (CI and the README install the package into a virtual
    # environment), so conda deployment is not claimed.
    conda: false
    apptainer: false
    apptainer+conda: false
  report: true
