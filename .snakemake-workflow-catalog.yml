usage:
  mandatory-flags:
    desc: >-
      None beyond --cores: config/config.yaml is the paper-scale study. Layer other
      settings with --configfile (config/README.md explains every key); the robustness
      studies are config/robustness*.yaml.
    flags: "--cores all"
  software-stack-deployment:
    conda: true
    apptainer: false
    apptainer+conda: false
  report: true
