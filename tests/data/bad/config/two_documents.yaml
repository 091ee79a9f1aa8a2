# "{}" ends the document: what follows is a second one, which a reader of the
# first alone would ignore (typo and all)
{}

frontend:
  typo: klt
