graph: bad
hosts: [master]
hostz: [client1]
components: {}
