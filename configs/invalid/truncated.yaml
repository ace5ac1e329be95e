graph: bad
hosts: [master
