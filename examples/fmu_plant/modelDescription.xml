<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Motor"
  guid="{6f1c2b9e-2d4a-4f0e-9a51-0d5c3e7b8a21}"
  description="DC motor: der(theta) = omega, der(omega) = -(b/J) omega + (K_t/J) u (examples/fmu_plant)"
  generationTool="dobcsim examples/fmu_plant (by hand)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="motor"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="A"><BaseUnit A="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N.m.s"><BaseUnit kg="1" m="2" s="-1"/></Unit>
    <Unit name="N.m/A"><BaseUnit kg="1" m="2" s="-2" A="-1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="theta" valueReference="1" causality="local" variability="continuous" initial="exact" description="shaft angle"><Real unit="rad" start="0.5"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="der(theta)" valueReference="2" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s" derivative="2"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="omega" valueReference="3" causality="local" variability="continuous" initial="exact" description="shaft speed"><Real unit="rad/s" start="0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="der(omega)" valueReference="4" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="4"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="u" valueReference="5" causality="input" variability="continuous" description="armature current"><Real unit="A" start="0"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="J" valueReference="6" causality="parameter" variability="fixed" initial="exact"><Real unit="kg.m2" start="0.01"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="b" valueReference="7" causality="parameter" variability="fixed" initial="exact"><Real unit="N.m.s" start="0.1"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="K_t" valueReference="8" causality="parameter" variability="fixed" initial="exact"><Real unit="N.m/A" start="0.05"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Derivatives>
      <Unknown index="3" dependencies="4"/>
      <Unknown index="5" dependencies="4 6"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="4"/>
      <Unknown index="5" dependencies="4 6 7 8 9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
