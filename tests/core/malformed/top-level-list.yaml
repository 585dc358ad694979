# expect: expected a mapping at the top level
- a
- b
