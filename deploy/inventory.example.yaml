# The host inventory of a rig: where each host of its graphs is on the network. Kept apart from
# the graph files, so a graph moves to another rig unchanged. Copy to deploy/inventory.yaml
# (or anywhere) and give it to `ptgraph run FILE --host NAME --inventory FILE` on each host,
# and to `ptgraph status FILE --inventory FILE` from any machine on the LAN.
hosts:
  master:  { address: 192.168.1.10, ssh: ptg@master }
  client1: { address: 192.168.1.21, ssh: ptg@client1 }
  client2: { address: 192.168.1.22, ssh: ptg@client2 }
