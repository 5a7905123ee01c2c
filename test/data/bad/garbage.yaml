this: is: not [valid yaml
  - {{{ ]]
	:::
