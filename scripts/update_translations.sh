#!/usr/bin/env bash
# Refreshes the station's Qt Linguist files (resources/translations/*.ts) from the sources: new
# texts are added as unfinished, texts no longer in the code are dropped. Translate the
# unfinished ones (Qt Linguist, `linguist resources/translations/apscr_station_ko.ts`, or an
# editor); the build compiles them, and the `translations_complete` test fails while one is
# missing.
# Usage: scripts/update_translations.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
# The include paths let lupdate resolve each class's namespace (its translation context).
exec lupdate -silent -locations none -no-obsolete -source-language en -target-language ko \
  -I app/station -I widgets/include -I widgets/model/include -I presenter/include -I core/include \
  app/station widgets presenter robot_link/src/session_review.cpp core/src \
  -ts resources/translations/apscr_station_ko.ts
