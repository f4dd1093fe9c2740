# Bash completion for GeoTet's tools, installed once per tool name into
# share/bash-completion/completions/. The options come from the tool's own
# --help (read once per shell and tool), so they never fall out of date; the
# values are completed by kind: the choices --help lists in {a,b}, files with
# the extensions an option or a tool's inputs take, nothing for numbers.

_geotet_help() {  # the tool's --help, cached in a variable per tool
  local var="_geotet_help_${1//-/_}"
  if [[ -z ${!var-} ]]; then
    printf -v "$var" '%s' "$("$1" --help 2>/dev/null)"
  fi
  printf '%s' "${!var}"
}

_geotet_files() {  # files whose names end in one of $1 ("mesh|msh"), and folders
  local had_extglob=1
  shopt -q extglob || { had_extglob=0; shopt -s extglob; }
  compopt -o filenames 2>/dev/null
  mapfile -t COMPREPLY < <(compgen -f -X "!*.@($1)" -- "$cur"; compgen -d -- "$cur")
  ((had_extglob)) || shopt -u extglob
}

_geotet() {
  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD - 1]}
  local tool=${COMP_WORDS[0]##*/} help models='gtc|ts|ml|off|obj|stl|ply|vtp|vtk'
  local meshes='mesh|msh|vtu'
  help=$(_geotet_help "$tool")
  COMPREPLY=()
  if [[ $prev == -* ]]; then
    # The line of --help that documents the option before the cursor.
    local line takes_value='^[[:space:]]*-[-A-Za-z0-9,]*[[:space:]]+[A-Z][A-Z:]*([[:space:]{=]|$)'
    line=$(grep -E -- "(^|[ ,])${prev}([ ,=]|\$)" <<<"$help" | head -n 1)
    if [[ $line =~ $takes_value ]]; then
      local choices
      choices=$(sed -n 's/.*:{\([^}]*\)}.*/\1/p' <<<"$line")
      if [[ -n $choices ]]; then
        mapfile -t COMPREPLY < <(compgen -W "${choices//,/ }" -- "$cur")
        return
      fi
      case $prev in
        -o | --output)
          case $tool in
            geo-mesh) _geotet_files mesh ;;
            mesh2vtu) _geotet_files vtu ;;
            mesh2flac3d) _geotet_files f3grid ;;
            geo-quality | geo-validate) _geotet_files 'txt|json' ;;
            *) _geotet_files gtc ;;
          esac ;;
        --input-format)
          case $tool in
            mesh2vtu | mesh2flac3d | geo-quality) mapfile -t COMPREPLY < <(compgen -W "auto mesh msh vtu" -- "$cur") ;;
            *) mapfile -t COMPREPLY < <(compgen -W "auto ${models//|/ }" -- "$cur") ;;
          esac ;;
        --seeds) _geotet_files 'seeds|txt' ;;
        --against | --box-surface) _geotet_files "$models" ;;
        --surfaces) _geotet_files vtp ;;
        --report) _geotet_files 'txt|json' ;;
        --write-problems) _geotet_files 'vtp|obj' ;;
      esac
      return  # numbers, names and the like: nothing to offer
    fi
  fi
  if [[ $cur == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "$(grep -oE -- '(^|[ ,])--?[A-Za-z][-A-Za-z0-9]*' <<<"$help" | tr -d ' ,' | sort -u)" -- "$cur")
    return
  fi
  case $tool in
    mesh2vtu | mesh2flac3d | geo-quality) _geotet_files "$meshes" ;;
    *) _geotet_files "$models" ;;
  esac
}

complete -F _geotet geo-validate geo-conform geo-orient geo-label geo-mesh geo-quality mesh2flac3d mesh2vtu
