# expect: the scenario file is empty
