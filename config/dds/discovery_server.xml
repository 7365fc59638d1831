<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The participant of fast-discovery-server when dobcsim-run starts it (start-discovery-server): UDPv4 only, no
  shared memory, so stopping it leaves nothing in /dev/shm. Its id, address and port come from the command line.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>dobcsim_ds_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="dobcsim.discovery_server" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>dobcsim_ds_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin><discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config></builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
