# bash completion for hydroarc (installed as
# share/bash-completion/completions/hydroarc): commands, each command's
# options, --set KEY= from `hydroarc keys`, controller names, files and folders.
_hydroarc() {
  local cur prev cmd
  cur=${COMP_WORDS[COMP_CWORD]}
  prev=${COMP_WORDS[COMP_CWORD-1]}
  cmd=${COMP_WORDS[1]}
  local commands="run tune compare campaign plot keys list diff"
  if [ "$COMP_CWORD" -eq 1 ]; then
    COMPREPLY=($(compgen -W "$commands --help --version" -- "$cur"))
    return
  fi
  case $prev in
    --set)
      local IFS=$'\n'
      COMPREPLY=($(compgen -S = -W "$(hydroarc keys 2>/dev/null | cut -d' ' -f1)" -- "$cur"))
      compopt -o nospace 2>/dev/null
      return ;;
    --controller)
      COMPREPLY=($(compgen -W "nnarc drc nnarc_state pid arc nnarc_dc all" -- "$cur"))
      return ;;
    --out|-o|--suite|--tuned)
      COMPREPLY=($(compgen -d -- "$cur"))
      return ;;
    --with|--config|--campaign)
      COMPREPLY=($(compgen -f -- "$cur"))
      return ;;
  esac
  local opts
  case $cmd in
    run) opts="--out --with --set --controller --force-gains --quiet --help" ;;
    tune) opts="--controller --config --budget --out --threads --campaign --set --quiet --help" ;;
    compare) opts="--suite --tuned --controller --out --threads --set --quiet --help" ;;
    campaign) opts="--out --threads --resume --quiet --set --print-scenario --sample --controller --scenario --help" ;;
    plot|diff) opts="--help" ;;
    keys) opts="--markdown --help" ;;
    list) opts="scenarios controllers profiles --suite --tuned --help" ;;
  esac
  if [[ $cur == -* ]] || [ "$cmd" = list ]; then
    COMPREPLY=($(compgen -W "$opts" -- "$cur"))
  else
    COMPREPLY=($(compgen -f -- "$cur"))
  fi
}
complete -o filenames -F _hydroarc hydroarc
