<?xml version="1.0" encoding="UTF-8"?>
<!-- irpos permissions of one enclave (OMG DDS Security 1.1), as SROS 2 writes them: one grant
     for the enclave's certificate subject, valid as long as the certificate, the allowed
     publish/subscribe topics of its role (irpos-keystore --role), everything else denied.
     irpos-keystore fills the @...@ fields and signs this file with the permissions CA. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="@ENCLAVE@">
      <subject_name>CN=@ENCLAVE@</subject_name>
      <validity>
        <not_before>@NOT_BEFORE@</not_before>
        <not_after>@NOT_AFTER@</not_after>
      </validity>
      <allow_rule>
        <domains>@DOMAINS@</domains>
@RULES@
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
