# Turns a ptgraph tool's --help page into a man page (roff, man macros), so that the manual
# has one source: the tables in the tool's own code.
#
#   TOOL --help | awk -v tool=ptgraph -v section=1 -v version=0.1.0 -f help_to_man.awk > TOOL.1
#
# The page's layout is the one every ptgraph tool prints: section headings in capitals at
# column 0; text at 4 spaces; under a heading, a term at 4 spaces with its description at 8
# or more; option and value tables as "TERM  DESCRIPTION" (two spaces or more between them)
# with continuation lines indented deeper. A blank line ends a block.

function escape(text,    out) {
  out = text
  gsub(/\\/, "\\e", out)
  gsub(/-/, "\\-", out)
  if (out ~ /^[.']/) out = "\\&" out
  return out
}

function indent_of(line) {
  match(line, /^ */)
  return RLENGTH
}

function strip(line) {
  sub(/^ +/, "", line)
  sub(/ +$/, "", line)
  return line
}

# Splits "TERM  DESCRIPTION" at its first run of two spaces or more; term_part/desc_part.
function split_term(text,    at) {
  if (match(text, /[^ ]  +[^ ]/)) {
    term_part = substr(text, 1, RSTART)
    desc_part = strip(substr(text, RSTART + 1))
    return 1
  }
  term_part = text
  desc_part = ""
  return 0
}

function emit_text(text) {
  if (text != "") print escape(text)
}

# A block where every line starts at the block's indent: running text.
function emit_paragraph(first, last, nested,    i) {
  print (nested ? ".IP" : ".PP")
  for (i = first; i <= last; i++) emit_text(strip(lines[i]))
}

# A block with deeper continuation lines or "TERM  DESCRIPTION" rows: a list of terms.
function emit_terms(first, last, base, nested,    i, width) {
  if (nested) print ".RS"
  width = term_width(first, last, base)
  for (i = first; i <= last; i++) {
    if (indent_of(lines[i]) == base && !split_term(strip(lines[i])) &&
        (i == last || indent_of(lines[i + 1]) == base)) {
      print ".PP"
      emit_text(strip(lines[i]))
    } else if (indent_of(lines[i]) == base) {
      split_term(strip(lines[i]))
      print ".TP " width "n"
      print "\\fB" escape(term_part) "\\fR"
      emit_text(desc_part)
    } else {
      emit_text(strip(lines[i]))
    }
  }
  if (nested) print ".RE"
}

# The description's column in the page, relative to the terms: the tag width that keeps it.
function term_width(first, last, base,    i, width, text) {
  width = 0
  for (i = first; i <= last; i++) {
    if (indent_of(lines[i]) == base) {
      text = strip(lines[i])
      if (split_term(text) && index(text, desc_part) - 1 > width) width = index(text, desc_part) - 1
    } else if (width == 0) {
      width = indent_of(lines[i]) - base
    }
  }
  return width > 0 ? width : 4
}

function is_term_block(first, last, base,    i, gaps) {
  gaps = 0
  for (i = first; i <= last; i++) {
    if (indent_of(lines[i]) > base) return 1
    if (split_term(strip(lines[i]))) gaps++
  }
  # Rows of a table have the gap, a note after them may not; a paragraph has it only by chance.
  return gaps == last - first + 1 || (gaps >= 2 && split_term(strip(lines[first])))
}

function flush_block(    base, nested) {
  if (count == 0) return
  base = indent_of(lines[1])
  if (heading == "NAME") {
    joined = ""
    for (i = 1; i <= count; i++) joined = joined (i > 1 ? " " : "") strip(lines[i])
    sub(/ - /, " \\- ", joined)
    print joined
  } else if (heading == "SYNOPSIS") {
    print ".nf"
    for (i = 1; i <= count; i++) print escape(substr(lines[i], 5))
    print ".fi"
  } else {
    # Blocks indented past the heading's items belong to the last term above them.
    nested = base > 4 && last_was_terms
    if (is_term_block(1, count, base)) {
      emit_terms(1, count, base, nested)
      if (!nested) last_was_terms = 1
    } else {
      emit_paragraph(1, count, nested)
      if (!nested) last_was_terms = 0
    }
  }
  count = 0
}

BEGIN {
  if (tool == "" || section == "") {
    print "help_to_man.awk: set -v tool=NAME -v section=N" > "/dev/stderr"
    exit 1
  }
  printf ".TH %s %s \"\" \"%s %s\" \"ptgraph manual\"\n", toupper(tool), section, tool, version
  print ".\\\" Generated from `" tool " --help` by tools/cmake/help_to_man.awk; edit the tool."
  print ".nh"
  print ".ad l"
  count = 0
}

/^[A-Z][A-Z ]*$/ {
  flush_block()
  heading = $0
  last_was_terms = 0
  print ".SH " heading
  next
}

/^ *$/ {
  flush_block()
  next
}

{
  lines[++count] = $0
}

END {
  flush_block()
}
